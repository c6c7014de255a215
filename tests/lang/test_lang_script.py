"""The whole language on one script, against its expected output."""
from __future__ import annotations

import subprocess
import sys
from pathlib import Path

DATA = Path(__file__).parent / "data"


def test_all_forms_script_output():
    r = subprocess.run([sys.executable, "-m", "irilike", str(DATA / "all_forms.irs")],
                       capture_output=True, text=True, cwd=DATA, timeout=60)
    assert r.returncode == 0, r.stderr
    assert r.stdout == (DATA / "all_forms.out").read_text()


def test_acceptance_one_liner():
    r = subprocess.run([sys.executable, "-m", "irilike", "-e",
                        'printf("%d %s\\n", list(1 + 2 * 3 ^ 2, "x" + 5));'],
                       capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stderr
    assert r.stdout == "19 x5\n"


def test_stdin_script_and_exit_status():
    r = subprocess.run([sys.executable, "-m", "irilike", "-"], input="a = 2; exit(a + 1);",
                       capture_output=True, text=True, timeout=60)
    assert r.returncode == 3


def test_version():
    r = subprocess.run([sys.executable, "-m", "irilike", "--version"], capture_output=True,
                       text=True, timeout=60)
    assert r.returncode == 0 and r.stdout.startswith("irilike ")


def test_no_init_skips_helpers():
    r = subprocess.run([sys.executable, "-m", "irilike", "--no-init", "-e", "x = max(1, 2);"],
                       capture_output=True, text=True, timeout=60)
    assert r.returncode == 1
    assert "max" in r.stderr


def test_timeout_stops_a_runaway_script():
    r = subprocess.run([sys.executable, "-m", "irilike", "--timeout", "0.5", "-e",
                        "while (1, x = 1);"], capture_output=True, text=True, timeout=60)
    assert r.returncode == 1
    assert "timeout" in r.stderr
    assert "<-e>:1:" in r.stderr


def test_redirected_stdin_runs_as_a_script(tmp_path):
    r = subprocess.run([sys.executable, "-m", "irilike"], input='printf("hi\\n", nil()); x = nope;',
                       capture_output=True, text=True, cwd=tmp_path, timeout=60)
    assert r.stdout == "hi\n"
    assert r.returncode == 1 and "undefined variable 'nope'" in r.stderr
