"""The live view: the display device of an interactive session, as a local web page.

``live.LiveView`` starts ``server.ViewServer`` (aiohttp, in a background thread, on
127.0.0.1 with a per-session token) at the first display call; the page (``static/``:
plain HTML, CSS and JavaScript) shows the display list as the illustration our pipeline
draws, turns a wireframe while the mouse drags and hands its view back to the session.
It talks to the language only through irilike.session.Session.  Only irilike.cli imports
this package, lazily.
"""
