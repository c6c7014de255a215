"""Binary data files (.ibd): irilike's own compact form of a data file.

IRIT's .ibd files are images of its C structures in memory (their layout that of
the IRIT build that wrote them), so they are not a format another program can
share; irilike's .ibd holds the same objects as its .itd text, exactly (numbers
written repr-exact), compressed with zlib behind a magic line.  IRIT's own .ibd
files are recognised and refused with a message saying how to convert them.
"""
from __future__ import annotations

import zlib

from irilike.lang.errors import IritError

MAGIC = b"IRILIKE-IBD 1\n"


def is_binary_name(path: str) -> bool:
    return path.lower().endswith((".ibd", ".ibd.gz"))


def pack(text: bytes) -> bytes:
    """The .ibd bytes of data-file text."""
    return MAGIC + zlib.compress(text, 6)


def unpack(data: bytes, path: str) -> bytes:
    """The data-file text of .ibd bytes (IritError naming ``path`` when they are not
    irilike's: IRIT's memory images, or damaged data)."""
    if not data.startswith(MAGIC):
        raise IritError(f"{path}: a binary data file irilike cannot read: IRIT writes its .ibd "
                        "files as images of its own memory structures; save the objects from IRIT "
                        "as a .itd text data file instead")
    try:
        return zlib.decompress(data[len(MAGIC):])
    except zlib.error as e:
        raise IritError(f"{path}: damaged binary data file ({e})") from None
