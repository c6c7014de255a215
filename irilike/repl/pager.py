"""A pager for long outputs of the shell (varlist(), help(""), a big list): a small
full-screen prompt_toolkit application, so it reads keys from the shell's own input
and starts no program (irilike runs no other programs: SECURITY.md).

Keys as in less: Space, PageDown, f or Ctrl-F a page on; b, PageUp or Ctrl-B a
page back; Enter, j or Down a line on; k or Up a line back; g or Home the top; G or
End the bottom; q, Escape or Ctrl-C leave (Ctrl-C drops nothing: the output was
all written to the pager).
"""
from __future__ import annotations

from typing import Any


def fits(text: str, rows: int) -> bool:
    """Whether ``text`` fits on a screen of ``rows`` lines (keeping one for the prompt)."""
    return text.count("\n") + (0 if text.endswith("\n") else 1) <= max(1, rows - 1)


def page(text: str, input: Any = None, output: Any = None) -> None:
    """Show ``text`` page by page until the user leaves (q)."""
    from prompt_toolkit.application import Application
    from prompt_toolkit.key_binding import KeyBindings
    from prompt_toolkit.layout import HSplit, Layout, Window
    from prompt_toolkit.layout.controls import FormattedTextControl

    lines = text.rstrip("\n").split("\n")
    state = {"top": 0}

    def visible() -> str:
        return "\n".join(lines[state["top"]:state["top"] + height()])

    # the visible lines only (long lines are cut at the edge, so a page is a page)
    body = Window(FormattedTextControl(visible), wrap_lines=False, always_hide_cursor=True)

    def height() -> int:
        info = body.render_info
        if info is not None:
            return max(1, info.window_height)
        try:  # keys before the first drawing: the screen less the status bar
            return max(1, app.output.get_size().rows - 1)
        except Exception:
            return 20

    def go(top: int) -> None:
        state["top"] = max(0, min(top, max(0, len(lines) - height())))

    def status() -> str:
        top = state["top"]
        last = min(len(lines), top + height())
        where = "(END)" if last >= len(lines) else f"{last * 100 // len(lines)}%"
        return f" lines {top + 1}-{last} of {len(lines)} {where}   Space: on, b: back, q: leave "

    bar = Window(FormattedTextControl(lambda: [("reverse", status())]), height=1)
    kb = KeyBindings()

    @kb.add("q")
    @kb.add("Q")
    @kb.add("escape", eager=True)
    @kb.add("c-c")
    def _quit(event: Any) -> None:
        event.app.exit()

    @kb.add(" ")
    @kb.add("f")
    @kb.add("pagedown")
    @kb.add("c-f")
    def _page_on(event: Any) -> None:
        if state["top"] + height() >= len(lines):  # at the end: Space leaves, as in more
            event.app.exit()
            return
        go(state["top"] + height())

    @kb.add("b")
    @kb.add("pageup")
    @kb.add("c-b")
    def _page_back(event: Any) -> None:
        go(state["top"] - height())

    @kb.add("enter")
    @kb.add("j")
    @kb.add("down")
    def _line_on(event: Any) -> None:
        go(state["top"] + 1)

    @kb.add("k")
    @kb.add("up")
    def _line_back(event: Any) -> None:
        go(state["top"] - 1)

    @kb.add("g")
    @kb.add("home")
    def _top(event: Any) -> None:
        go(0)

    @kb.add("G")
    @kb.add("end")
    def _bottom(event: Any) -> None:
        go(len(lines))

    app: Application[None] = Application(layout=Layout(HSplit([body, bar])), key_bindings=kb,
                                         full_screen=True, input=input, output=output)
    app.run()
