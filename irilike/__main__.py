"""`python -m irilike` is the `irilike` command."""
import sys

from .cli import main

sys.exit(main())
