"""Start-up registers the built-ins from an index and imports their modules on first
use: no geometry, no numpy, until a script makes some."""
from __future__ import annotations

import subprocess
import sys

from irilike.library._index import BUILTINS
from irilike.library.setup import builtin_index


def test_the_index_lists_every_built_in_where_it_is_defined():
    # regenerate with: python -c "from irilike.library.setup import write_index; write_index()"
    assert builtin_index() == BUILTINS


def _fresh(src: str) -> str:
    code = ("import sys, io\nfrom irilike.session import Session\n"
            "s = Session(out=io.StringIO(), err=io.StringIO())\n"
            f"o = s.run({src!r})\n"
            "print(o.ok or o.exit_status == 0, 'numpy' in sys.modules, s.state.out.getvalue().strip())\n")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    return r.stdout.strip()


def test_a_session_without_geometry_never_imports_numpy():
    # numbers, functions, strings: the interpreter alone
    assert _fresh("a = 1 + 2; f = function(x): return = x * x; b = f(a); s = \"x\" + \"y\"; "
                  "if (b == 9, exit(0));") == "True False"


def test_geometry_imports_what_it_needs_and_the_lazy_variables_are_right():
    out = _fresh("printf(\"%f\\n\", list(coord(point(0, 0, 0) * view_mat * rotx(0), 0)));")
    assert out == "True True 0.000000"
    # a value of a type whose module nobody imported yet (a curve read from a file, say)
    # still finds its operators: the first miss imports the rest
    out = _fresh("c = cbezier(list(ctlpt(E2, 0, 0), ctlpt(E2, 1, 1))) * tx(1); "
                 "printf(\"%f\\n\", list(coord(coord(c, 1), 1)));")
    assert out == "True True 2.000000"


def test_the_start_up_parse_cache_follows_the_file(tmp_path, monkeypatch):
    import os

    from irilike.library import setup
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    a = setup._parsed("/x/init.irs", "a = 1;\nb = 2;\n")
    cached = list((tmp_path / "irilike").glob("init-*.pickle"))
    assert len(a) == 2 and len(cached) == 1
    assert len(setup._parsed("/x/init.irs", "a = 1;\nb = 2;\n")) == 2       # from the cache
    assert len(setup._parsed("/x/init.irs", "a = 1;\n")) == 1               # new text, new parse
    # a cache file others could have written is not read
    os.chmod(cached[0], 0o666)
    with open(cached[0], "wb") as fh:
        fh.write(b"not a pickle")
    os.chmod(cached[0], 0o666)
    assert len(setup._parsed("/x/init.irs", "a = 1;\nb = 2;\n")) == 2


def test_a_parse_cached_by_another_build_of_the_parser_is_not_read(tmp_path, monkeypatch):
    # a build whose nodes have other fields (FuncDef.source came after the cache) wrote
    # the cache at the same path and version: its digest of the parser differs
    import os
    import shutil

    from irilike.lang import ast
    from irilike.library import setup
    here = os.path.dirname(ast.__file__)
    other = tmp_path / "lang"
    other.mkdir()
    for name in ("ast.py", "lexer.py", "parser.py"):
        shutil.copy(os.path.join(here, name), other / name)
    assert setup.code_fingerprint(str(other)) == setup.code_fingerprint()
    with open(other / "ast.py", "a") as fh:
        fh.write("# another field somewhere\n")
    assert setup.code_fingerprint(str(other)) != setup.code_fingerprint()
    # and the cache file's name follows the digest
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))
    setup._parsed("/x/init.irs", "a = 1;\n")
    monkeypatch.setattr(setup, "_PARSER_FILES", ("ast.py", "lexer.py"))
    setup._parsed("/x/init.irs", "a = 1;\n")
    assert len(list((tmp_path / "cache" / "irilike").glob("init-*.pickle"))) == 2


def test_the_shell_s_journal_makes_no_geometry_either():
    # undo and the log on, as in the shell: noting the variables before each statement
    # leaves the predefined matrices unmade (no numpy for numbers alone)
    code = ("import sys, io\nfrom irilike.session import Session\n"
            "s = Session(out=io.StringIO(), err=io.StringIO())\ns.enable_undo()\n"
            "for t in ('a = 1;', 'a = a + 1;', 'f = function(x): return = x * a;', 'b = f(3);'):\n"
            "    assert s.run(t).ok\n"
            "print('numpy' in sys.modules, s.get('b'))\n")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip() == "False 6.0"
