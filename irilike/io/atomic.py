"""Atomic file writes: a temporary file in the same directory, then a rename."""
from __future__ import annotations

import contextlib
import os
import tempfile
from typing import BinaryIO, Iterator


class WriteError(OSError):
    """The file asked for cannot be written (its folder is missing or not writable)."""


def atomic_write(path: str, data: bytes | str) -> None:
    """Write ``data`` to ``path`` so that readers see the old file or the whole new one."""
    if isinstance(data, str):
        data = data.encode("utf-8")
    with atomic_file(path) as f:
        f.write(data)


@contextlib.contextmanager
def atomic_file(path: str) -> Iterator[BinaryIO]:
    """A binary file to write that replaces ``path`` atomically when the block ends without
    an error (the old file stays as it was otherwise); for output too big to build in memory."""
    directory = os.path.dirname(os.path.abspath(path))
    try:
        fd, tmp = tempfile.mkstemp(prefix=".tmp-", suffix="-" + os.path.basename(path), dir=directory)
    except OSError as e:
        # the error is about the file asked for, not the temporary one beside it
        raise WriteError(e.errno, e.strerror, path) from None
    try:
        # mkstemp makes the file private; give it the permissions a plain open() would
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)
        with os.fdopen(fd, "wb") as f:
            yield f
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        raise
