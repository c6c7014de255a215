"""irilike in a real terminal (a pseudo-terminal): for what only a terminal shows, the
progress line, the pager, Ctrl-C typed as a key."""
from __future__ import annotations

import fcntl
import os
import re
import struct
import subprocess
import sys
import termios
import threading
import time


class Terminal:
    """An irilike process whose standard streams are a pseudo-terminal of rows x cols."""

    def __init__(self, args: list[str], cwd: str, rows: int = 24, cols: int = 100) -> None:
        master, slave = os.openpty()
        fcntl.ioctl(slave, termios.TIOCSWINSZ, struct.pack("HHHH", rows, cols, 0, 0))
        env = dict(os.environ, TERM="xterm", IRILIKE_HISTORY="", PROMPT_TOOLKIT_NO_CPR="1",
                   COLUMNS=str(cols), LINES=str(rows))

        def controlling_terminal() -> None:  # so that Ctrl-C on it sends SIGINT
            fcntl.ioctl(0, termios.TIOCSCTTY, 0)
        self.proc = subprocess.Popen([sys.executable, "-m", "irilike", *args], stdin=slave,
                                     stdout=slave, stderr=slave, cwd=cwd, env=env,
                                     start_new_session=True, preexec_fn=controlling_terminal)
        os.close(slave)
        self.fd = master
        self.buf = b""
        self._lock = threading.Lock()
        self._reader = threading.Thread(target=self._read, daemon=True)
        self._reader.start()

    def _read(self) -> None:
        while True:
            try:
                data = os.read(self.fd, 65536)
            except OSError:
                return
            if not data:
                return
            with self._lock:
                self.buf += data

    @property
    def text(self) -> str:
        with self._lock:
            return self.buf.decode("utf-8", "replace")

    def send(self, keys: str) -> None:
        os.write(self.fd, keys.encode())

    def expect(self, pattern: str, timeout: float = 60.0, start: int = 0) -> re.Match:
        """Wait until ``pattern`` (a regular expression) shows in the output after ``start``."""
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            m = re.compile(pattern).search(self.text, start)
            if m:
                return m
            if self.proc.poll() is not None:
                time.sleep(0.2)
                m = re.compile(pattern).search(self.text, start)
                if m:
                    return m
                raise AssertionError(f"irilike ended ({self.proc.returncode}) without {pattern!r}:\n"
                                     + self.text[-3000:])
            time.sleep(0.05)
        raise AssertionError(f"no {pattern!r} within {timeout} s:\n" + self.text[-3000:])

    def close(self) -> int:
        try:
            return self.proc.wait(timeout=30)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            return self.proc.wait()
        finally:
            os.close(self.fd)
