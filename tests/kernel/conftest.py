"""The kernel spec installed once into a temporary prefix, as a user would install it."""
from __future__ import annotations

import os

import pytest

from irilike.cli import main


@pytest.fixture(scope="session")
def jupyter_env(tmp_path_factory) -> dict[str, str]:
    """An environment whose Jupyter finds the irilike kernel spec (installed by
    ``irilike kernel install --prefix``) and keeps its files in a temporary directory."""
    root = tmp_path_factory.mktemp("jupyter")
    with pytest.MonkeyPatch.context() as mp:
        mp.setenv("IPYTHONDIR", str(root / "ipython"))   # jupyter_client would make ~/.ipython
        assert main(["kernel", "install", "--prefix", str(root / "prefix")]) == 0
    env = dict(os.environ)
    env.update(JUPYTER_PATH=str(root / "prefix" / "share" / "jupyter"),
               JUPYTER_RUNTIME_DIR=str(root / "runtime"), JUPYTER_DATA_DIR=str(root / "data"),
               JUPYTER_CONFIG_DIR=str(root / "config"), IPYTHONDIR=str(root / "ipython"),
               JUPYTER_PLATFORM_DIRS="1")
    return env
