"""The kernel spec and ``irilike kernel install``: tell Jupyter how to start the kernel."""
from __future__ import annotations

import argparse
import json
import os
import sys
import tempfile
from typing import Any, Sequence

from . import KERNEL_NAME

DESCRIPTION = """\
Register the irilike kernel with Jupyter (notebook, lab, jupyter console), as the
kernel spec "irilike": cells then run in one persistent irilike session.  The spec
starts this Python ({python}), so install it from the environment irilike is
installed in.  Without an option it goes to the system-wide Jupyter directory
(usually needs root); --user installs for you alone, --sys-prefix into this Python's
environment (a virtual environment's own Jupyter finds it), --prefix DIR into
DIR/share/jupyter/kernels (then set JUPYTER_PATH=DIR/share/jupyter).  Installing
again replaces the spec."""


def kernel_json(python: str | None = None) -> dict[str, Any]:
    """The kernel.json of the spec: this Python runs ``-m irilike.kernel``."""
    return {
        "argv": [python or sys.executable, "-m", "irilike.kernel", "-f", "{connection_file}"],
        "display_name": "irilike",
        "language": "irilike",
        "interrupt_mode": "signal",   # SIGINT: stops a running cell as Ctrl-C does in the shell
        # ipykernel imports debugpy, which warns about frozen modules at every start (we have no
        # debugger to miss breakpoints in)
        "env": {"PYDEVD_DISABLE_FILE_VALIDATION": "1"},
        "metadata": {"debugger": False},
    }


def write_spec(directory: str, python: str | None = None) -> str:
    """Write the spec's files into ``directory`` (created if needed); returns it."""
    os.makedirs(directory, exist_ok=True)
    with open(os.path.join(directory, "kernel.json"), "w", encoding="utf-8") as fh:
        json.dump(kernel_json(python), fh, indent=1)
        fh.write("\n")
    return directory


def install(user: bool = False, prefix: str | None = None) -> str:
    """Install the spec with jupyter_client (system-wide unless ``user`` or ``prefix``);
    returns the directory it went to.  OSError when that is not writable."""
    from jupyter_client.kernelspec import KernelSpecManager
    with tempfile.TemporaryDirectory() as tmp:
        src = write_spec(os.path.join(tmp, KERNEL_NAME))
        return str(KernelSpecManager().install_kernel_spec(src, KERNEL_NAME, user=user, prefix=prefix))


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="irilike kernel",
                                description="The irilike Jupyter kernel.")
    sub = p.add_subparsers(dest="action", metavar="install", required=True)
    inst = sub.add_parser("install", help="register the kernel spec with Jupyter",
                          description=DESCRIPTION.format(python=sys.executable),
                          formatter_class=argparse.RawDescriptionHelpFormatter)
    where = inst.add_mutually_exclusive_group()
    where.add_argument("--user", action="store_true",
                       help="install for the current user (~/.local/share/jupyter/kernels)")
    where.add_argument("--sys-prefix", action="store_true",
                       help=f"install into this Python's environment ({sys.prefix})")
    where.add_argument("--prefix", metavar="DIR",
                       help="install into DIR/share/jupyter/kernels")
    return p


def main(argv: Sequence[str]) -> int:
    """``irilike kernel install [--user | --sys-prefix | --prefix DIR]``; the exit status."""
    args = _parser().parse_args(list(argv))
    prefix = sys.prefix if args.sys_prefix else args.prefix
    try:
        path = install(user=args.user, prefix=prefix)
    except ImportError as e:
        print(f"irilike kernel install: needs jupyter_client ({e}); pip install jupyter_client",
              file=sys.stderr)
        return 1
    except OSError as e:
        hint = "" if args.user or prefix else " (try --user, or --sys-prefix in a virtual environment)"
        print(f"irilike kernel install: cannot install the kernel spec: {e.strerror or e}"
              f"{': ' + e.filename if getattr(e, 'filename', None) else ''}{hint}", file=sys.stderr)
        return 1
    print(f"installed the irilike kernel spec in {path}")
    return 0
