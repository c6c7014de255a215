"""`python -m irilike.kernel -f CONNECTION_FILE`: the kernel process Jupyter starts
(the kernel spec's argv, see spec.py)."""
from .kernel import launch

launch()
