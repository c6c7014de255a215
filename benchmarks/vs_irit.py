"""Benchmark: irilike against IRIT's own C tools on the same work (issue 18's rows).

Rows (inputs made here, by irilike, in a temporary directory; IRIT reads our files):
  scene    illustrt -s -l 0.02 -t 0.02 | irit2ps -W 0.006 -d -u - on an everyday scene
           (a table, a mug: Booleans of primitives; a saucer: a surface of revolution)
  union    a running union: 20 spheres and 30 cylinders added one by one, resolution 32
  startup  the interpreter started and stopped
  interp   a 100 000-iteration loop and a recursive fib(20) in the language
  teapot   a teapot data file (--teapot: IRIT's data/ai_tea.itd, 4 patches; else our
           stdlib teapot, 32 patches), illustrt -s -I 60 -l 0.003 -t 0.02 | irit2ps -W 0.01 -d -u -,
           ours also in one process (irilike illustrate)

For each: the median over --repeat runs of the wall time and of the CPU time (user +
system of the child processes: on a shared machine the CPU time moves less).  IRIT's
columns need IRIT built (its bin directory with irit, illustrt and irit2ps: --irit-bin,
else $IRIT_BIN; IRIT_PATH is set to it).
Run:  python benchmarks/vs_irit.py [--repeat 3] [--rows scene,teapot] [--irit-bin DIR]
"""
from __future__ import annotations

import argparse
import os
import resource
import shutil
import statistics
import subprocess
import tempfile
import time

SCENE = """resolution = 32;
top = box(point(-1, -0.6, 0.7), 2, 1.2, 0.08);
leg = cylin(point(0, 0, 0), vector(0, 0, 0.7), 0.06, 3);
table = top + leg * trans(vector(-0.85, -0.45, 0)) + leg * trans(vector(0.85, -0.45, 0))
      + leg * trans(vector(-0.85, 0.45, 0)) + leg * trans(vector(0.85, 0.45, 0));
mug = cylin(point(0, 0, 0.78), vector(0, 0, 0.3), 0.12, 3)
    - cylin(point(0, 0, 0.81), vector(0, 0, 0.3), 0.1, 3)
    + torus(point(0.13, 0, 0.93), vector(0, 1, 0), 0.08, 0.02);
saucer = surfrev(cbspline(3, list(ctlpt(E3, 0, 0, 0.78), ctlpt(E3, 0.3, 0, 0.78), ctlpt(E3, 0.35, 0, 0.81),
         ctlpt(E3, 0.33, 0, 0.8), ctlpt(E3, 0.05, 0, 0.79)), list(KV_OPEN)));
view_mat = rotz(-35) * rotx(-62) * scale(vector(0.8, 0.8, 0.8)) * trans(vector(0, 0, -0.4));
save("scene", list(view_mat, table, mug, saucer));
"""
UNION = """resolution = 32;
m = sphere(vector(0, 0, 0), 0.3);
for (i = 1, 1, 19, m = m + sphere(vector(cos(i * 0.7) * 0.8, sin(i * 0.7) * 0.8, i * 0.05), 0.25));
for (i = 1, 1, 30, m = m + cylin(vector(cos(i) * 0.5, sin(i) * 0.5, -0.5), vector(0.1, 0.2, 1.5), 0.08, 3));
printf("%f\\n", list(volume(m)));
"""
INTERP = """s = 0; for (i = 1, 1, 100000, s = s + i * 2);
fib = function(n): if (n < 2, return = n, return = fib(n - 1) + fib(n - 2));
f = fib(20);
"""
TEAPOT = 'include("teapot.irs"); save("teapot", teapot);'
FLAGS = {"scene": ("-s -l 0.02 -t 0.02", "-W 0.006 -d -u"),
         "teapot": ("-s -I 60 -l 0.003 -t 0.02", "-W 0.01 -d -u")}


def _run(cmd: str, cwd: str, env: dict) -> tuple[float, float]:
    """(wall, CPU) seconds of one shell command, which must succeed."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    r = subprocess.run(cmd, shell=True, cwd=cwd, env=env, stdout=subprocess.DEVNULL,
                       stderr=subprocess.PIPE, stdin=subprocess.DEVNULL)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if r.returncode != 0:
        raise SystemExit(f"failed ({r.returncode}): {cmd}\n{r.stderr.decode(errors='replace')[-800:]}")
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return wall, cpu


def _median(cmd: str, cwd: str, env: dict, repeat: int) -> tuple[float, float]:
    runs = [_run(cmd, cwd, env) for _ in range(repeat)]
    return statistics.median(w for w, _ in runs), statistics.median(c for _, c in runs)


def _irit_script(d: str, name: str, body: str) -> str:
    path = os.path.join(d, name + ".irt")
    with open(path, "w") as f:
        f.write(body + "exit();\n")
    return f"yes '' | irit -t -s -q {name}.irt"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--rows", default="scene,union,startup,interp,teapot")
    ap.add_argument("--irit-bin", default=os.environ.get("IRIT_BIN", ""))
    ap.add_argument("--cmd", default="irilike", help="how to start irilike")
    ap.add_argument("--teapot", default="", help="the teapot data file (IRIT's data/ai_tea.itd); "
                                                 "default: stdlib/teapot.irs saved by irilike")
    a = ap.parse_args()
    rows = a.rows.split(",")
    env = dict(os.environ)
    irit = a.irit_bin if a.irit_bin and os.path.isfile(os.path.join(a.irit_bin, "irit")) else ""
    if irit:
        env["IRIT_PATH"] = irit.rstrip("/") + "/"
        env["PATH"] = irit + os.pathsep + env["PATH"]
    stdlib = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "stdlib")
    c = a.cmd
    print(f"load average {os.getloadavg()[0]:.2f} (2 cores); median of {a.repeat}; wall / CPU seconds")
    print(f"{'row':<9} {'IRIT':>15} {'irilike':>15} {'ratio (CPU)':>12}")
    with tempfile.TemporaryDirectory() as d:
        shutil.copy(os.path.join(stdlib, "teapot.irs"), d)
        made = [("scene", SCENE)] + ([] if a.teapot else [("teapot", TEAPOT)])
        for name, src in made:
            if name in rows:
                subprocess.run([*c.split(), "-e", src + " exit();"], cwd=d, check=True)
        if a.teapot:
            shutil.copy(a.teapot, os.path.join(d, "teapot.itd"))
        base: dict[str, tuple[float, float]] = {}
        for row in rows:
            cases: list[tuple[str, str, str]] = []   # (label, IRIT command, our command)
            if row in FLAGS:
                il, ps = FLAGS[row]
                f = f"{row}.itd"
                cases.append((row, f"illustrt {il} {f} | irit2ps {ps} - > irit.ps",
                              f"{c} illustrt {il} {f} | {c} irit2ps {ps} - > ours.ps"))
                cases.append((row + " (1 process)", "",
                              f"{c} illustrate {f} -o one.ps --illustrt '{il}' --irit2ps '{ps}'"))
            elif row == "union":
                with open(os.path.join(d, "union.irs"), "w") as fh:
                    fh.write(UNION)
                cases.append((row, _irit_script(d, "union", UNION) if irit else "", f"{c} union.irs"))
            elif row == "startup":
                cases.append((row, _irit_script(d, "nothing", "") if irit else "", f"{c} -e 'exit();'"))
            elif row == "interp":
                with open(os.path.join(d, "interp.irs"), "w") as fh:
                    fh.write(INTERP)
                cases.append((row, _irit_script(d, "interp", INTERP) if irit else "",
                              f"{c} interp.irs"))
                # the language alone: the same run less the start-up
                cases.append((row + " - startup", "", ""))
            for label, ic, oc in cases:
                if label.endswith(" - startup"):
                    if "interp" in base and "startup" in base:
                        (iw, icpu), (ow, ocpu) = base["interp"], base["startup"]
                        print(f"{label:<9} {'':>15} {iw - ow:>6.3f} / {icpu - ocpu:<6.3f}")
                    continue
                theirs = _median(ic, d, env, a.repeat) if ic and irit else None
                ours = _median(oc, d, env, a.repeat)
                base[label] = ours
                if row == "startup":
                    base["startup"] = ours
                t = f"{theirs[0]:>6.3f} / {theirs[1]:<6.3f}" if theirs else f"{'-':>15}"
                ratio = f"{ours[1] / theirs[1]:.2f}x" if theirs and theirs[1] > 0 else ""
                print(f"{label:<9} {t} {ours[0]:>6.3f} / {ours[1]:<6.3f} {ratio:>12}", flush=True)


if __name__ == "__main__":
    main()
