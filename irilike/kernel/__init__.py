"""The Jupyter kernel of the language: notebook cells run in one irilike session.

``kernel.py`` is the kernel (on ipykernel's wrapper-kernel base), ``output.py`` turns
what a cell prints and draws into Jupyter messages' content, ``spec.py`` writes and
installs the kernel spec (``irilike kernel install``) and ``__main__.py`` is the
process Jupyter starts.  Like every front end it reaches the language only through
irilike.session.Session; ipykernel is imported only here, so the ``irilike`` command
starts without it.
"""

KERNEL_NAME = "irilike"
