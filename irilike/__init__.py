"""irilike: an IRIT-style solid modeling shell with a line-illustration backend."""
__version__ = "0.1.0"
