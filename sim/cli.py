"""The ``sloshtray`` command line: one entry point, one module per subcommand.

Each command module defines ``NAME``, ``HELP``, ``add_arguments(parser)`` and ``run(args) -> int``.
The entry point lives in ``sim`` because it is the one part allowed to import all the others.
Bad input raises :class:`InputError`; it is printed as one sentence and the exit status is 2.
"""

from __future__ import annotations

import argparse
import importlib
import sys
from collections.abc import Sequence

from threadpoolctl import threadpool_limits

from sloshtray.identification.errors import InputError

COMMAND_MODULES: tuple[str, ...] = (
    "sloshtray.identification.modes_command",
    "sloshtray.control.plan_command",
    "sloshtray.identification.identify_command",
    "sloshtray.sim.replay_command",
    "sloshtray.control.validate_command",
    "sloshtray.sim.episode_command",
    "sloshtray.sim.sweep_command",
)


def build_parser() -> argparse.ArgumentParser:
    """The argument parser with every available subcommand."""
    parser = argparse.ArgumentParser(
        prog="sloshtray",
        description="Serve a water-filled Martini glass with a UR3e, fast, without sloshing.",
    )
    subparsers = parser.add_subparsers(dest="command", metavar="COMMAND")
    for module_name in COMMAND_MODULES:
        module = importlib.import_module(module_name)
        sub = subparsers.add_parser(module.NAME, help=module.HELP, description=module.HELP)
        module.add_arguments(sub)
        sub.set_defaults(run=module.run)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit status (2 for bad input)."""
    parser = build_parser()
    args = parser.parse_args(argv)
    if not hasattr(args, "run"):
        parser.print_help()
        return 0
    try:
        # All dense algebra here is small (planner, condensed FE, IK): one BLAS thread is fastest,
        # and threads fighting over two cores made a 4x4 expm 100x slower.
        with threadpool_limits(limits=1, user_api="blas"):
            return int(args.run(args) or 0)
    except InputError as exc:
        print(f"sloshtray {args.command}: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"sloshtray {args.command}: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
