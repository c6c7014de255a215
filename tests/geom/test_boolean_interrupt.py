"""A Ctrl-C while manifold3d evaluates a Boolean result (geom/booleans.py): the statement
stops, and the result, and results built on it before, still give their polygons later
(manifold3d keeps a cancelled node cancelled; the tree is built again from the operands)."""
from __future__ import annotations

import _thread
import io
import threading
import time

import numpy as np

from irilike.lang.state import State
from irilike.library.setup import new_interpreter
from irilike.session import Session


def _interrupt_when_manifold_works(timeout: float = 60.0) -> threading.Thread:
    """Ctrl-C (KeyboardInterrupt in the main thread) once manifold3d's worker runs."""
    def watch() -> None:
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            if any(t.name == "irilike-manifold" for t in threading.enumerate()):
                time.sleep(0.05)
                _thread.interrupt_main()
                return
            time.sleep(0.005)
    t = threading.Thread(target=watch, daemon=True)
    t.start()
    return t


def test_an_interrupted_evaluation_leaves_the_result_and_its_users_whole():
    err = io.StringIO()
    s = Session(interp=new_interpreter(State(out=io.StringIO(), err=err)))
    assert s.run("resolution = 300; a = sphere(point(0, 0, 0), 1); b = sphere(point(0.5, 0, 0), 1);"
                 "c = a - b; d = c + sphere(point(0, 0, 1), 0.5);").ok
    watcher = _interrupt_when_manifold_works()
    out = s.run("n = sizeof(c);")        # the polygons are read back (evaluated) here
    watcher.join()
    assert not out.ok and "1:5: stopped: interrupted" in err.getvalue()
    assert s.get("n") is None and s.get("c") is not None
    # once more, undisturbed: the same polygons as the same Boolean made afresh
    assert s.run("n = sizeof(c); e = a - b; m = sizeof(e); f = e + sphere(point(0, 0, 1), 0.5);"
                 "k = sizeof(d); j = sizeof(f);").ok, err.getvalue()
    assert s.get("n") == s.get("m") > 1000 and s.get("k") == s.get("j") > s.get("n") / 2
    c, e, d, f = (s.get(x) for x in "cedf")
    assert np.array_equal(c.verts, e.verts) and np.array_equal(c.index, e.index)
    assert np.array_equal(d.verts, f.verts) and np.array_equal(d.source, f.source)
