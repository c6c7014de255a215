"""`irilike kernel install`: the kernel spec Jupyter starts the kernel from."""
from __future__ import annotations

import json
import subprocess
import sys

import pytest
from jupyter_client.kernelspec import KernelSpecManager

from irilike.cli import main


@pytest.fixture(autouse=True)
def _no_home_files(tmp_path, monkeypatch):
    # jupyter_client's spec manager makes ~/.ipython (IPython's kernel directory) when it looks
    monkeypatch.setenv("IPYTHONDIR", str(tmp_path / "ipython"))


def _spec(kernels_dir) -> dict:
    spec = KernelSpecManager(kernel_dirs=[str(kernels_dir)]).get_kernel_spec("irilike")
    assert spec.language == "irilike" and spec.display_name == "irilike"
    assert spec.interrupt_mode == "signal"
    return spec.to_dict()


def test_install_into_a_prefix(tmp_path, capsys):
    assert main(["kernel", "install", "--prefix", str(tmp_path)]) == 0
    kernels = tmp_path / "share" / "jupyter" / "kernels"
    spec = _spec(kernels)
    assert spec["argv"] == [sys.executable, "-m", "irilike.kernel", "-f", "{connection_file}"]
    assert spec["env"] == {"PYDEVD_DISABLE_FILE_VALIDATION": "1"} and spec["metadata"] == {"debugger": False}
    assert f"installed the irilike kernel spec in {kernels / 'irilike'}" in capsys.readouterr().out
    # again: replaced, not an error
    assert main(["kernel", "install", "--prefix", str(tmp_path)]) == 0
    assert json.loads((kernels / "irilike" / "kernel.json").read_text())["language"] == "irilike"


def test_install_for_the_user_and_into_sys_prefix(tmp_path, monkeypatch):
    monkeypatch.setenv("JUPYTER_DATA_DIR", str(tmp_path / "data"))
    assert main(["kernel", "install", "--user"]) == 0
    _spec(tmp_path / "data" / "kernels")
    monkeypatch.setattr(sys, "prefix", str(tmp_path / "env"))
    assert main(["kernel", "install", "--sys-prefix"]) == 0
    _spec(tmp_path / "env" / "share" / "jupyter" / "kernels")


def test_an_unwritable_place_is_a_clear_error(tmp_path, capsys):
    blocker = tmp_path / "a_file"
    blocker.write_text("not a directory")
    assert main(["kernel", "install", "--prefix", str(blocker)]) == 1
    err = capsys.readouterr().err
    assert err.startswith("irilike kernel install: cannot install the kernel spec: ") and "Traceback" not in err


@pytest.mark.parametrize("argv", [["kernel"], ["kernel", "bogus"], ["kernel", "install", "--user", "--prefix", "x"]])
def test_bad_command_lines_are_usage_errors(argv, capsys):
    with pytest.raises(SystemExit) as e:
        main(argv)
    assert e.value.code == 2 and "usage: irilike kernel" in capsys.readouterr().err


def test_the_help_of_the_command():
    out = subprocess.run([sys.executable, "-m", "irilike", "kernel", "install", "--help"],
                         capture_output=True, text=True, check=True).stdout
    assert out.startswith("usage: irilike kernel install [-h] [--user | --sys-prefix | --prefix DIR]")
    assert "Register the irilike kernel with Jupyter" in out and "JUPYTER_PATH" in out
    top = subprocess.run([sys.executable, "-m", "irilike", "--help"], capture_output=True, text=True).stdout
    assert "irilike kernel install [--user | --sys-prefix | --prefix DIR]" in top


def test_the_command_starts_without_the_kernel_s_libraries():
    code = ("import sys\nfrom irilike.cli import main\nassert main(['-e', 'a = 1;']) == 0\n"
            "print(sorted(m for m in ('ipykernel', 'jupyter_client', 'zmq', 'irilike.kernel') if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]"
