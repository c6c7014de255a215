"""PNG output: our EPS rasterized by Ghostscript (the `gs` program), at irit2ps -r dpi.

Ghostscript runs with -dSAFER on a file we wrote, into a private temporary
directory; the PNG is then written atomically like every other output.
"""
from __future__ import annotations

import os
import shutil
import subprocess
import tempfile

from ..lang.errors import IritError
from .output import write_output
from .pdf import page_box
from .postscript import postscript_text
from .style import Styled

#: largest PNG side in pixels (a 2400 dpi poster would need gigabytes)
MAX_PIXELS_SIDE = 20000
GS_TIMEOUT = 120.0


def find_ghostscript() -> str:
    """The Ghostscript executable, or an IritError saying what to install."""
    gs = shutil.which("gs")
    if gs is None:
        raise IritError("writing PNG needs Ghostscript (the 'gs' program), which is not installed: "
                        "install it (Debian/Ubuntu: apt-get install ghostscript; macOS: brew install "
                        "ghostscript), or write .pdf, .svg or .ps instead")
    return gs


def png_bytes(st: Styled, title: str = "irilike") -> bytes:
    """The drawing as PNG bytes: the EPS of it through Ghostscript at st.opts.dpi."""
    gs = find_ghostscript()
    dpi = float(st.opts.dpi)
    bb = page_box(st)[0]
    side = max(bb[2] - bb[0], bb[3] - bb[1]) * dpi / 72.0
    if side > MAX_PIXELS_SIDE:
        raise IritError(f"a PNG at {dpi:g} dpi would be {side:.0f} pixels across (at most "
                        f"{MAX_PIXELS_SIDE}); lower -r")
    device = "png16m" if st.color or (st.opts.background is not None) else "pnggray"
    with tempfile.TemporaryDirectory(prefix="irilike-png-") as tmp:
        eps = os.path.join(tmp, "in.eps")
        png = os.path.join(tmp, "out.png")
        with open(eps, "w", encoding="ascii") as f:
            f.write(postscript_text(st, title))
        cmd = [gs, "-q", "-dSAFER", "-dBATCH", "-dNOPAUSE", "-dEPSCrop", f"-sDEVICE={device}",
               f"-r{dpi:g}", "-dGraphicsAlphaBits=4", "-dTextAlphaBits=4", f"-sOutputFile={png}", eps]
        try:
            r = subprocess.run(cmd, capture_output=True, text=True, timeout=GS_TIMEOUT)
        except subprocess.TimeoutExpired:
            raise IritError(f"Ghostscript took over {GS_TIMEOUT:g} s to draw the PNG") from None
        except OSError as e:
            raise IritError(f"cannot run Ghostscript ({gs}): {e.strerror or e}") from None
        if r.returncode != 0 or not os.path.exists(png):
            msg = (r.stderr or r.stdout).strip().splitlines()
            raise IritError("Ghostscript could not draw the PNG" + (f": {msg[-1]}" if msg else ""))
        with open(png, "rb") as f:
            return f.read()


def write_png(st: Styled, path: str | None, title: str = "irilike") -> int:
    """Write the PNG to ``path`` atomically (stdout when None); returns its size in bytes."""
    data = png_bytes(st, title)
    write_output(path, data)
    return len(data)
