"""Files: atomic saves survive a kill, loading never writes, paths are plain paths,
and infinity / NaN never reach a file."""
from __future__ import annotations

import os
import random
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from hard_helpers import quiet_interp, run_guarded
from irilike.io.itd import load_itd


def _snapshot(d: Path) -> dict[str, tuple[int, int]]:
    return {str(p.relative_to(d)): (p.stat().st_size, p.stat().st_mtime_ns)
            for p in d.rglob("*")}


def test_save_is_atomic_under_kill(tmp_path):
    """Kill a saving process at random moments: the file is the old one or the new one,
    whole, never a torn mixture."""
    target = tmp_path / "obj.itd"
    small = "box(point(0, 0, 0), 1, 1, 1)"
    big = "sphere(point(0, 0, 0), 1)"
    env = dict(os.environ, PYTHONWARNINGS="ignore")
    subprocess.run([sys.executable, "-m", "irilike", "--no-init", "-e",
                    f'save("{target}", {small});'], check=True, env=env, timeout=60)
    n_small = load_itd(str(target))[0].n_records
    # The writer alternates the small and a big object forever.
    script = (f'resolution = 120; a = {small}; b = {big}; '
              f'while (1, save("{target}", b); save("{target}", a));')
    rnd = random.Random(3)
    seen = set()
    for _ in range(5):
        p = subprocess.Popen([sys.executable, "-m", "irilike", "--no-init", "-e", script],
                             env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        time.sleep(0.7 + rnd.random() * 0.6)
        p.send_signal(signal.SIGKILL)
        p.wait(timeout=30)
        objs = load_itd(str(target))  # a torn file would fail to parse or count short
        assert len(objs) == 1
        n = objs[0].n_records
        assert n == n_small or n == 120 * 60 or n > 1000, n
        seen.add(n == n_small)
    # Only whole files; stray temporaries from the killed writer are hidden dot-files.
    assert [f.name for f in tmp_path.iterdir() if not f.name.startswith(".tmp-")] == ["obj.itd"]


def test_save_failure_keeps_the_old_file(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    interp, _, _ = quiet_interp()
    assert run_guarded(interp, 'save("keep", box(point(0,0,0), 1, 1, 1));') is None
    before = (tmp_path / "keep.itd").read_bytes()
    # A value that cannot be written (a user function) fails before touching the file.
    e = run_guarded(interp, 'f = function(x): return = x; save("keep", f);')
    assert e is not None
    assert (tmp_path / "keep.itd").read_bytes() == before
    # Infinity never reaches a file: the old file stays.  (No built-in makes one any
    # more, so the object is built directly.)
    from irilike.model.geom import PolyObj
    inf_obj = PolyObj.from_triangles([[0, 0, 0], [1, 0, 0], [float("inf"), 1, 0]], [[0, 1, 2]])
    interp.state.set("bad", inf_obj)
    e = run_guarded(interp, 'save("keep", bad);')
    assert e is not None and "not finite" in e.message
    assert (tmp_path / "keep.itd").read_bytes() == before
    e = run_guarded(interp, 'save("keep.stl", bad);')
    assert e is not None and not (tmp_path / "keep.stl").exists()
    assert sorted(f.name for f in tmp_path.iterdir()) == ["keep.itd"]


def test_loading_never_writes(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    interp, _, _ = quiet_interp()
    src = ('b = box(point(0,0,0), 1, 1, 1); save("a", b); save("g.itd.gz", b); '
           'save("m.stl", b); save("m.obj", b);')
    assert run_guarded(interp, src) is None
    (tmp_path / "broken.itd").write_text("[OBJECT X [POLYGON 3\n[1 2")
    snap = _snapshot(tmp_path)
    time.sleep(0.01)
    for name in ("a", "g.itd.gz", "m.stl", "m.obj"):
        assert run_guarded(interp, f'x = load("{name}");') is None, name
    assert run_guarded(interp, 'x = load("broken");') is not None
    assert run_guarded(interp, 'x = load("missing");') is not None
    assert _snapshot(tmp_path) == snap


@pytest.mark.parametrize("name", [
    "$(touch PWNED)", "`touch PWNED`", "| touch PWNED", "x; touch PWNED", "PWNED\n",
    "~/PWNED", "&& touch PWNED",
])
def test_include_and_load_paths_are_plain(tmp_path, monkeypatch, name):
    monkeypatch.chdir(tmp_path)
    interp, _, _ = quiet_interp()
    lit = name.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n")
    for fn in ("include", "load"):
        e = run_guarded(interp, f'{fn}("{lit}");')
        assert e is not None and ("cannot find" in e.message or "no such file" in e.message)
    assert list(tmp_path.iterdir()) == []
    assert not (Path.home() / "PWNED").exists()


def test_a_file_name_with_shell_characters_is_just_a_name(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    interp, _, _ = quiet_interp()
    assert run_guarded(interp, 'save("a;b $(x)", point(1, 2, 3)); p = load("a;b $(x)");') is None
    assert (tmp_path / "a;b $(x).itd").is_file()
    assert interp.state.get("p").xyz.tolist() == [1.0, 2.0, 3.0]


def test_no_builtin_runs_a_shell_command():
    """IRIT's system/exec are not built-ins; only the PNG writer starts Ghostscript
    (with -dSAFER), for a .png output."""
    from irilike.lang.builtins import REGISTRY
    from irilike.library.setup import load_builtin_modules
    load_builtin_modules()
    assert not {"system", "exec", "shell", "popen"} & set(REGISTRY)
    import irilike.library as lib
    libdir = Path(lib.__file__).parent
    for f in libdir.glob("*.py"):
        text = f.read_text()
        assert "os.system" not in text and "shell=True" not in text, f.name
        assert "os.popen" not in text, f.name
        assert "subprocess" not in text, f.name
    # Ghostscript runs only from the PNG writer, on a file we wrote, with -dSAFER
    import irilike.illustrate as il
    for f in Path(il.__file__).parent.glob("*.py"):
        text = f.read_text()
        assert "os.system" not in text and "shell=True" not in text and "os.popen" not in text, f.name
        if "subprocess" in text:
            assert f.name == "raster.py" and "-dSAFER" in text, f.name
