"""Writing an output file whole (or not at all), or to stdout."""
from __future__ import annotations

import os
import sys


def write_output(path: str | None, data: bytes) -> None:
    """``data`` to ``path`` atomically with the usual permissions, or to stdout for None / '-'."""
    if path is None or path == "-":
        sys.stdout.flush()
        sys.stdout.buffer.write(data)
        sys.stdout.buffer.flush()
        return
    from ..io.atomic import atomic_write
    atomic_write(path, data)
    # the temporary file was private; a finished drawing gets the permissions of a new file
    mask = os.umask(0)
    os.umask(mask)
    try:
        os.chmod(path, 0o666 & ~mask)
    except OSError:
        pass
