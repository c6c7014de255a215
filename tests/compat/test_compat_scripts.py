"""Whole scripts of our own in IRIT's style: they run to the end, print in IRIT's
formats, save what they build, never block on display calls, and are fast."""
from __future__ import annotations

import subprocess
import sys
import time

import numpy as np
from tests.compat.compat_helpers import run_vars

from irilike.io.itd import load_itd
from irilike.model.geom import POLYGONS, POLYLINES, Surface

SCRIPT = r"""
save_mat = view_mat;
save_res = resolution;
resolution = 16;
b1 = box( vector( -1, -1, -1 ), 2, 2, 2 );
c1 = cylin( vector( 0, 0, -2 ), vector( 0, 0, 4 ), 0.5, 3 );
body = b1 - c1;
attrib( body, "rgb", "255,0,0" );
color( body, red );
ICrv = iritstate( "intercrv", true );
crv = b1 * c1;
ICrv = iritstate( "intercrv", ICrv );
free( ICrv );
half = nth( planeclip( body, plane( 0, 0, 1, 0 ) ), 1 );
tube = swpcircsrf( edge3d( 0, 0, 0, 0, 0, 2 ), 0.1, 0 );
view( list( view_mat, body ), on );
interact( list( body, crv ) );
viewanim( 0, 1, 0.1 );
pause();
printf( "%d %d %5.2f\n", list( sizeof( crv ), thisobj( "tube" ) == surface_type, volume( body ) ) );
save( "compat_out", list( body, crv, half, tube ) );
resolution = save_res;
view_mat = save_mat;
"""


def test_script_runs_prints_and_saves(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    out, v = run_vars(SCRIPT, "body", "crv", "half")
    vol = 8 - 16 / 2 * 0.25 * np.sin(2 * np.pi / 16) * 2   # box minus the inscribed 16-gon prism
    assert out.split()[-3:] == ["2", "1", f"{vol:5.2f}".strip()]
    assert v["crv"].kind == POLYLINES and v["crv"].n_records == 2   # the hole's rims, top and bottom
    assert v["half"].kind == POLYGONS
    assert v["half"].verts[v["half"].index][:, 2].min() >= -1e-12
    objs = load_itd(str(tmp_path / "compat_out.itd"))
    assert len(objs) == 1
    items = objs[0].items
    assert [type(o).__name__ for o in items] == ["PolyObj", "PolyObj", "PolyObj", "Surface"]
    assert items[0].kind == POLYGONS and items[1].kind == POLYLINES
    assert items[0].get_attr("rgb") == "255,0,0"
    assert isinstance(items[3], Surface)


def test_cli_runs_a_display_script_without_blocking(tmp_path):
    script = tmp_path / "disp.irt"
    script.write_text("a = sphere(vector(0, 0, 0), 1);\ninteract(a);\npause();\nviewclear();\n"
                      "viewobj(a);\nmilisleep(1);\nbeep();\nprintf(\"done %d\\n\", list(1));\n")
    r = subprocess.run([sys.executable, "-m", "irilike", str(script)], cwd=tmp_path, stdin=subprocess.DEVNULL,
                       capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip().endswith("done 1")


def test_union_loop_of_thirty_primitives_is_fast():
    src = ("resolution = 32;\nm = sphere(point(0, 0, 0), 0.6);\n"
           "for (i = 1, 1, 15,\n"
           "    m = m + sphere(point(i * 0.5, 0, 0), 0.4):\n"
           "    m = m + cylin(point(i * 0.5 - 0.5, 0, 0), vector(0.5, 0, 0), 0.15, 3));\n")
    t0 = time.perf_counter()
    _, v = run_vars(src, "m")
    dt = time.perf_counter() - t0
    m = v["m"]
    assert m.kind == POLYGONS and m.n_records > 5000
    # IRIT takes about 1.2 s for this; we measured about 0.8 s; allow for a slow machine
    assert dt < 6.0
