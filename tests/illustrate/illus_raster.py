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


def rasterize_cropped(gs: str, path: Path, dpi: int = 100) -> np.ndarray:
    """(H, W) uint8 grey image of an EPS (cropped to its BoundingBox) or a PDF (its page)."""
    out = path.with_suffix(path.suffix + ".pgm")
    crop = ["-dEPSCrop"] if path.suffix.lower() in (".eps", ".ps") else []
    r = subprocess.run([gs, "-q", "-dSAFER", "-dBATCH", "-dNOPAUSE", "-sDEVICE=pgmraw", *crop,
                        f"-r{dpi}", f"-sOutputFile={out}", str(path)],
                       capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stdout + r.stderr
    return read_pnm(out.read_bytes())


def read_pnm(data: bytes) -> np.ndarray:
    """Pixels of a binary PGM (P5, grey) or PPM (P6, made grey) file."""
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
    w, h = int(fields[1]), int(fields[2])
    ch = 3 if fields[0] == b"P6" else 1
    img = np.frombuffer(data[pos + 1:pos + 1 + w * h * ch], dtype=np.uint8).reshape(h, w, ch)
    return img.min(axis=2)


def read_png(data: bytes) -> np.ndarray:
    """Pixels of an 8-bit grey or RGB(A) PNG, made grey (the darkest channel)."""
    import struct
    import zlib
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    pos, idat, w = 8, [], 0
    while pos < len(data):
        n, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + n]
        if kind == b"IHDR":
            w, h, depth, ctype = struct.unpack(">IIBB", body[:10])
            assert depth == 8 and ctype in (0, 2, 6), (depth, ctype)
            ch = {0: 1, 2: 3, 6: 4}[ctype]
        elif kind == b"IDAT":
            idat.append(body)
        pos += 12 + n
    raw = np.frombuffer(zlib.decompress(b"".join(idat)), dtype=np.uint8).reshape(h, 1 + w * ch)
    out = np.zeros((h, w * ch), dtype=np.int32)
    prev = np.zeros(w * ch, dtype=np.int32)
    for y in range(h):          # PNG filters run along each row (a loop per row, in a test)
        f, line = raw[y, 0], raw[y, 1:].astype(np.int32)
        if f == 0:
            cur = line
        elif f == 2:
            cur = (line + prev) & 255
        else:
            cur = np.zeros_like(line)
            for x in range(len(line)):
                a = cur[x - ch] if x >= ch else 0
                b = prev[x]
                c = prev[x - ch] if x >= ch else 0
                if f == 1:
                    pred = a
                elif f == 3:
                    pred = (a + b) // 2
                else:
                    p = a + b - c
                    pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                    pred = a if pa <= pb and pa <= pc else (b if pb <= pc else c)
                cur[x] = (line[x] + pred) & 255
        out[y] = cur
        prev = cur
    img = out.reshape(h, w, ch)[:, :, :3 if ch >= 3 else 1]
    return img.min(axis=2).astype(np.uint8)


def crop_to_ink(img: np.ndarray, level: int = 250) -> np.ndarray:
    """The image cut to the box of its inked pixels (pages laid out differently align)."""
    rows = np.flatnonzero((img < level).any(axis=1))
    cols = np.flatnonzero((img < level).any(axis=0))
    if len(rows) == 0:
        return img
    return img[rows[0]:rows[-1] + 1, cols[0]:cols[-1] + 1]


def ink_agreement(a: np.ndarray, b: np.ndarray, level: int = 128, slack: int = 0) -> tuple[float, float]:
    """(ratio of dark pixels a / b, intersection over union of the dark pixels) of two
    images of the same drawing, the smaller padded with white to the larger's size.
    With ``slack`` the second figure is the smaller share of either's ink that lies
    within ``slack`` pixels of the other's (for drawings registered a pixel apart)."""
    h, w = max(a.shape[0], b.shape[0]), max(a.shape[1], b.shape[1])
    pa = np.full((h, w), 255, np.uint8)
    pb = np.full((h, w), 255, np.uint8)
    pa[:a.shape[0], :a.shape[1]] = a
    pb[:b.shape[0], :b.shape[1]] = b
    da, db = pa < level, pb < level
    ratio = float(da.sum()) / max(float(db.sum()), 1.0)
    if slack:
        def grow(m: np.ndarray) -> np.ndarray:
            g = np.pad(m, slack)
            out = np.zeros_like(m)
            for dy in range(2 * slack + 1):
                for dx in range(2 * slack + 1):
                    out |= g[dy:dy + m.shape[0], dx:dx + m.shape[1]]
            return out
        near = min(float((da & grow(db)).sum()) / max(float(da.sum()), 1.0),
                   float((db & grow(da)).sum()) / max(float(db.sum()), 1.0))
        return ratio, near
    return ratio, float((da & db).sum()) / max(float((da | db).sum()), 1.0)
