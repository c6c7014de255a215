"""irilike: an IRIT-style solid modeling shell with a line-illustration backend."""
import os as _os

__version__ = "0.1.0"

# numpy's BLAS would start a thread a core, spinning between the tiny matrix
# products we do: on two cores they take the CPU the other process of an
# `illustrt | irit2ps` pipe needs (and counted 4x the instructions).  One thread,
# unless the user asked for more before numpy was imported.
_os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
