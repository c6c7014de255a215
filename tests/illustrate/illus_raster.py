"""Test helper: rasterize PostScript with Ghostscript and read the pixels (no PIL needed)."""
from __future__ import annotations

import subprocess
from pathlib import Path

import numpy as np

PAGE_W, PAGE_H = 612, 792  # fixed media in points, so pixel positions are predictable


def rasterize(gs: str, ps_path: Path, dpi: int = 72) -> tuple[np.ndarray, str]:
    """(H, W) uint8 grey image (255 white) and Ghostscript's stdout+stderr text."""
    out = ps_path.with_suffix(".pgm")
    r = subprocess.run([gs, "-q", "-dSAFER", "-dBATCH", "-dNOPAUSE", "-sDEVICE=pgmraw",
                        f"-r{dpi}", f"-dDEVICEWIDTHPOINTS={PAGE_W}",
                        f"-dDEVICEHEIGHTPOINTS={PAGE_H}", "-dFIXEDMEDIA",
                        f"-sOutputFile={out}", str(ps_path)],
                       capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stdout + r.stderr
    data = out.read_bytes()
    # P5 header: magic, width, height, maxval (comment lines may come between), then pixels
    fields, pos = [], 0
    while len(fields) < 4:
        while data[pos:pos + 1].isspace():
            pos += 1
        if data[pos:pos + 1] == b"#":
            pos = data.index(b"\n", pos) + 1
            continue
        end = pos
        while not data[end:end + 1].isspace():
            end += 1
        fields.append(data[pos:end])
        pos = end
    assert fields[0] == b"P5"
    w, h = int(fields[1]), int(fields[2])
    img = np.frombuffer(data[pos + 1:pos + 1 + w * h], dtype=np.uint8).reshape(h, w)
    return img, r.stdout + r.stderr


def to_pixel(x: float, y: float, size: float = 7.0, dpi: int = 72) -> tuple[int, int]:
    """(row, col) of a view-space point on the page the writer lays out."""
    from irilike.illustrate.postscript import page_transform
    cx, cy, k = page_transform(size)
    px = (cx + k * x) * dpi / 72.0
    py = (PAGE_H - (cy + k * y)) * dpi / 72.0
    return int(round(py)), int(round(px))


def ink(img: np.ndarray, row: int, col: int, r: int = 1) -> int:
    """Darkest value in a small window (0 black, 255 white)."""
    return int(img[max(row - r, 0):row + r + 1, max(col - r, 0):col + r + 1].min())
