"""``python -m sloshtray``: the command line."""

import sys

from sloshtray.sim.cli.console import main

sys.exit(main())
