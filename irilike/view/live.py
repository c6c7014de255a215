"""The shell's live view: the server started on the first display call (or at once with
``irilike --view``), its URL said in one line, a browser opened when asked.

This module imports no server library: ``irilike`` starts as fast as before, and aiohttp
is loaded only when a display call (or --view) starts the server.
"""
from __future__ import annotations

import sys
import threading
from typing import Any, TextIO


class LiveView:
    """One session's display device in the browser (see the module text).

    ``attach()`` hooks it to the session; it then starts by itself at the first display
    call.  A server that cannot start is said once and never tried again: the preview file
    goes on as before.  Nothing here waits for a browser.
    """

    def __init__(self, session: Any, *, open_browser: bool = False, err: TextIO | None = None,
                 port: int = 0) -> None:
        self.session = session
        self.open_browser = open_browser
        self.err = err
        self.port = port
        self.server: Any = None
        self._failed = False
        self._opened = False
        self._opener: threading.Thread | None = None

    def attach(self) -> None:
        """Start at the first display call; let ``interact`` in the shell take the page's view."""
        self.session.on_display_call(self._on_display_call)
        self.session.set_view_source(self.current_view)

    @property
    def url(self) -> str | None:
        """The page's address (None before the server runs)."""
        return None if self.server is None else str(self.server.url)

    def start(self) -> str | None:
        """Start the server now if it is not running; its URL (None when it cannot start)."""
        if self.server is not None or self._failed:
            return self.url
        stream = self.err if self.err is not None else self.session.state.err
        try:
            from .server import ViewServer
            server = ViewServer(self.session, port=self.port)
            url = server.start()
        except (ImportError, OSError, RuntimeError) as e:
            self._failed = True
            print(f"view: the live view could not start ({e}); the preview file is still written",
                  file=stream)
            return None
        self.server = server
        self.session.on_display(server.publish)
        self.session.on_preview(server.take_preview)
        print(f"view: live view at {url}", file=stream)
        self._maybe_open()
        return url

    def stop(self) -> None:
        """Stop the server (the shell is ending); the pages say so."""
        server, self.server = self.server, None
        if server is not None:
            server.stop()
        if self._opener is not None:
            # a browser asked for just before the end is at least started (its launcher
            # may run as long as the browser: never longer than this)
            self._opener.join(1.0)

    def current_view(self) -> Any:
        """The view a connected page shows (4x4 array), or None."""
        server = self.server
        return None if server is None else server.current_view()

    def _on_display_call(self, _name: str) -> None:
        if self.server is None:
            self.start()
        else:
            self._maybe_open()

    def _maybe_open(self) -> None:
        """Open a browser page once: --open, or iritstate("ViewOpen", on)."""
        if self._opened or self.server is None:
            return
        flag = self.session.iritstate("ViewOpen")
        if not (self.open_browser or (type(flag) is float and flag != 0)):
            return
        self._opened = True
        url = self.server.url

        def run() -> None:
            import webbrowser
            try:
                if not webbrowser.open(url, new=2):
                    print("view: no browser could be opened; open the address above by hand", file=sys.stderr)
            except Exception as e:  # the shell goes on without a browser
                print(f"view: the browser did not open: {e}", file=sys.stderr)
        # (a browser named in $BROWSER may run in the foreground: never wait for it)
        self._opener = threading.Thread(target=run, name="irilike-view-open", daemon=True)
        self._opener.start()
