"""The example notebook runs from start to end under `jupyter nbconvert --execute`."""
from __future__ import annotations

import base64
import shutil
import subprocess
import sys
from pathlib import Path

import nbformat

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
NOTEBOOK = EXAMPLES / "fig01_teapot.ipynb"


def _nbconvert() -> list[str]:
    jupyter = Path(sys.executable).with_name("jupyter")
    return [str(jupyter), "nbconvert"] if jupyter.exists() else [sys.executable, "-m", "nbconvert"]


def test_the_committed_notebook_is_clean_and_is_figure_1():
    nb = nbformat.read(NOTEBOOK, as_version=4)
    nbformat.validate(nb)
    assert nb.metadata.kernelspec.name == "irilike" and nb.metadata.language_info.name == "irilike"
    code = [c for c in nb.cells if c.cell_type == "code"]
    assert all(not c.outputs and c.execution_count is None for c in code)   # no stale outputs
    script = (EXAMPLES / "fig01_teapot.irs").read_text()
    illustrate = next(line for line in script.splitlines() if line.startswith("illustrate("))
    assert illustrate in code[-1].source                  # the same figure as the script's


def test_nbconvert_executes_the_teapot_notebook(jupyter_env, tmp_path):
    shutil.copy(NOTEBOOK, tmp_path)
    done = subprocess.run(_nbconvert() + ["--to", "notebook", "--execute", NOTEBOOK.name,
                                          "--output", "executed.ipynb"],
                          cwd=tmp_path, env=jupyter_env, capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    nb = nbformat.read(tmp_path / "executed.ipynb", as_version=4)
    outputs = [o for c in nb.cells if c.cell_type == "code" for o in c.outputs]
    assert [o.output_type for o in outputs] == ["stream", "stream", "display_data"]
    assert outputs[0].text.startswith("32\nBezier surface: orders 4x4")
    assert outputs[1].name == "stderr" and outputs[1].text.startswith("illustrate: wrote fig01.ps (EPS, ")
    data = outputs[2].data
    assert data["text/plain"] == "<drawing of fig01.ps>"
    assert data["image/svg+xml"].startswith("<?xml") and data["image/svg+xml"].count("<line") > 5000
    if shutil.which("gs"):
        assert base64.b64decode(data["image/png"]).startswith(b"\x89PNG")
    assert (tmp_path / "fig01.ps").read_bytes().startswith(b"%!PS-Adobe")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["executed.ipynb", "fig01.ps", "fig01_teapot.ipynb"]
