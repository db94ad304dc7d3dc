"""The ``sloshtray`` console script and ``python -m sloshtray``: Ctrl-C is quiet from the first line.

Importing this module (the console script does it first thing) makes Ctrl-C exit 130 with one line
and no traceback (:func:`~sloshtray.sim.cli.interrupted_outside_main`) until
:func:`~sloshtray.sim.cli.main` takes over, which turns it into its own "interrupted" sentence while a
command runs (temporary files removed) and hands it back on return. Only the interpreter's own
start-up before this import (``site``) is out of reach. A SIGINT the parent ignores (a background
job) stays ignored.
"""

from __future__ import annotations

import signal

from sloshtray.sim.cli import interrupted_outside_main, main

if signal.getsignal(signal.SIGINT) is signal.default_int_handler:
    signal.signal(signal.SIGINT, interrupted_outside_main)

__all__ = ["main"]
