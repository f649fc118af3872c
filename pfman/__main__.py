"""`python -m pfman ...` runs the command line (pfman.cli)."""
import sys

from .cli import main

sys.exit(main())
