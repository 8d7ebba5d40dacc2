"""``python -m graspopt``: the command line (see graspopt.cli)."""

import sys

from .cli import main

sys.exit(main())
