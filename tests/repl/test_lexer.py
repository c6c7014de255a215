"""The language's Pygments lexer: the shell's, and Pygments' "irilike" for other tools."""
from __future__ import annotations

import subprocess
import sys

from pygments.lexers import get_lexer_by_name, get_lexer_for_filename
from pygments.token import Comment, Keyword, Name, Number, String

from irilike.repl.lexer import IrilikeLexer, make_lexer

CODE = 'b = sphere(point(0, 0, 0), 1.5); # ball\nfor (i = 1, 1, 3, printf("%d\\n", list(i)));\n'


def _tokens(lexer) -> list[tuple[object, str]]:
    return [(t, v) for t, v in lexer.get_tokens(CODE) if v.strip()]


def test_pygments_finds_the_lexer_by_name_and_by_file_name():
    # through the entry point in pyproject.toml (the kernel's language_info names it)
    assert isinstance(get_lexer_by_name("irilike"), IrilikeLexer)
    assert isinstance(get_lexer_for_filename("fig01_teapot.irs"), IrilikeLexer)


def test_tokens_of_a_line():
    toks = _tokens(get_lexer_by_name("irilike"))
    assert (Name, "b") in toks and (Name.Builtin, "sphere") in toks and (Name.Builtin, "point") in toks
    assert (Number, "1.5") in toks and (Comment.Single, "# ball") in toks
    assert (Keyword, "for") in toks and (String, '"%d\\n"') in toks and (Name, "i") in toks


def test_the_shell_can_name_its_own_builtins():
    toks = _tokens(make_lexer(["Point"])())
    assert (Name.Builtin, "point") in toks and (Name, "sphere") in toks


def test_importing_the_lexer_loads_no_library():
    # Pygments may import the plugin in any program: the library is read on first use only
    code = ("import sys, irilike.repl.lexer as m; "
            "print(any(k.startswith('irilike.library') for k in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"
