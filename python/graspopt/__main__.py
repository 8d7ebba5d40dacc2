"""``python -m graspopt``: the command line (see graspopt.cli)."""

import sys

try:
    from .cli import main
except KeyboardInterrupt:  # Ctrl-C while the command line loads: as during a command (the package's own import: __init__)
    sys.stderr.write("graspopt: interrupted\n")
    sys.exit(130)

sys.exit(main())
