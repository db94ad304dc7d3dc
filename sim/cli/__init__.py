"""The ``sloshtray`` command line: one entry point, one module per subcommand.

Each command module defines ``NAME``, ``HELP``, ``add_arguments(parser)`` and ``run(args) -> int``,
and is listed in :data:`COMMANDS` under its ``NAME``.
The entry point lives in ``sim`` because it is the one part allowed to import all the others.

Every failure is one sentence on stderr: bad input (:class:`InputError`), any other
:class:`SloshtrayError`, an operating-system error (a full disk, a path under /proc; the sentence
names the path) and running out of memory exit with status 2. Ctrl-C exits 130 quietly at any time,
start-up included; SIGTERM exits 143 after removing temporary files. The outputs of a command are
published together when it returns (:func:`sloshtray.files.published_together`).
"""

from __future__ import annotations

import os
import signal
import sys
from collections.abc import Sequence
from typing import NoReturn

COMMANDS: dict[str, str] = {
    "modes": "sloshtray.sim.cli.modes",
    "identify": "sloshtray.sim.cli.identify",
    "plan": "sloshtray.sim.cli.plan",
    "evaluate": "sloshtray.sim.cli.evaluate",
    "robustness": "sloshtray.sim.cli.robustness",
    "episode": "sloshtray.sim.cli.episode",
    "export": "sloshtray.sim.cli.export",
    "validate": "sloshtray.sim.cli.validate",
    "sweep": "sloshtray.sim.cli.sweep",
    "replay": "sloshtray.sim.cli.replay",
}
"""Subcommand name -> its module, in the order ``sloshtray --help`` lists them (the pipeline's)."""

INTERRUPTED = 130  # 128 + SIGINT, as a shell reports Ctrl-C
TERMINATED = 128 + signal.SIGTERM


def _chosen_command(argv: Sequence[str]) -> str | None:
    """The subcommand named on the command line, if any: the first word that is not an option."""
    first = next((word for word in argv if not word.startswith("-")), None)
    return first if first in COMMANDS else None


def build_parser(only: str | None = None):  # -> argparse.ArgumentParser (imported lazily)
    """The argument parser; with ``only``, just that subcommand's module is imported.

    Importing a command pulls in its stack (MuJoCo, gmsh, scikit-fem, rerun), so a command imports
    only what it runs; the full list (for ``--help``) imports them all. Every option declared with
    ``type=float`` or ``type=int`` is made to refuse NaN, inf and '1_6'
    (:func:`sloshtray.arguments.harden`).
    """
    import argparse
    import importlib
    import re

    from sloshtray.arguments import harden, positive_float
    from sloshtray.sizes import DEFAULT_MEMORY_LIMIT

    class OneSentenceParser(argparse.ArgumentParser):
        """An argparse parser whose errors are one line, like every other failure (no usage).

        A word that starts with '-' and a digit is a value, lists included (``--start
        -0.15,0.2,0.25``, ``--via "-0.1,0.3,0.2;0,0.4,0.2"``, ``--frequency-error -5:5:11``): no
        option starts with a digit, and argparse alone takes only a single number for a value.
        """

        def __init__(self, *args, **kwargs) -> None:
            super().__init__(*args, **kwargs)
            self._negative_number_matcher = re.compile(r"^-\.?[0-9][0-9.eE:,;+-]*$")

        def error(self, message: str) -> NoReturn:
            self.exit(2, f"{self.prog}: error: {message}\n")

    parser = OneSentenceParser(
        prog="sloshtray",
        description="Serve a water-filled Martini glass with a UR3e, fast, without sloshing.",
    )
    from sloshtray import __version__

    parser.add_argument("--version", action="version", version=f"sloshtray {__version__}")
    subparsers = parser.add_subparsers(
        dest="command", metavar="COMMAND", parser_class=OneSentenceParser
    )
    for name, module_name in COMMANDS.items():
        if only is not None and name != only:
            continue
        module = importlib.import_module(module_name)
        sub = subparsers.add_parser(name, help=module.HELP, description=module.HELP)
        module.add_arguments(sub)
        sub.add_argument(
            "--max-memory",
            type=positive_float,
            default=DEFAULT_MEMORY_LIMIT / 1e9,
            metavar="GB",
            help=f"refuse work estimated to need more memory ({DEFAULT_MEMORY_LIMIT / 1e9:g})",
        )
        harden(sub)
        sub.set_defaults(run=module.run)
    return parser


def interrupted_outside_main(signum: int, frame: object) -> None:
    """Ctrl-C before or after :func:`main` (installed by :mod:`.console`): nothing is open or
    half-written then, so leave at once with one line."""
    os.write(2, b"sloshtray: interrupted\n")
    os._exit(INTERRUPTED)


def _terminate(signum: int, frame: object) -> None:
    from sloshtray.errors import Terminated

    raise Terminated


def _os_error_sentence(exc: OSError) -> str:
    """One sentence for an operating-system error, naming the path when there is one."""
    reason = exc.strerror or str(exc) or type(exc).__name__
    if exc.filename is None:
        return f"{reason}."
    return f"Cannot use '{exc.filename}': {reason}."


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit status (2 for any failure, 130 for Ctrl-C).

    ``--help`` raises SystemExit(0) as argparse does; a bad option returns argparse's status 2.
    """
    argv = sys.argv[1:] if argv is None else list(argv)
    command = _chosen_command(argv) or ""
    prefix = f"sloshtray {command}".rstrip()
    try:
        previous = signal.signal(signal.SIGTERM, _terminate)
    except ValueError:  # not the main thread (an embedding application): leave SIGTERM alone
        previous = None
    # The console script's quiet exit (sloshtray.sim.cli.console) gives way to KeyboardInterrupt
    # while a command runs, so that its temporary files are removed; it is back on return.
    quiet = previous is not None and signal.getsignal(signal.SIGINT) is interrupted_outside_main
    try:
        if quiet:
            signal.signal(signal.SIGINT, signal.default_int_handler)
        return _run(argv, prefix)
    except KeyboardInterrupt:
        print(f"{prefix}: interrupted", file=sys.stderr)
        return INTERRUPTED
    finally:
        if previous is not None:
            signal.signal(signal.SIGTERM, previous)
        if quiet:
            signal.signal(signal.SIGINT, interrupted_outside_main)


def _run(argv: list[str], prefix: str) -> int:
    """Parse and run, turning every expected failure into one sentence and an exit status."""
    from sloshtray.errors import SloshtrayError, Terminated

    try:
        parser = build_parser(_chosen_command(argv))
        try:
            args = parser.parse_args(argv)
        except SystemExit as exc:  # argparse printed the problem; --help (status 0) exits as usual
            if not exc.code:
                raise
            return int(exc.code)
        if not hasattr(args, "run"):
            parser.print_help()
            return 0
        import warnings

        from sloshtray.files import published_together
        from sloshtray.sizes import memory_limit
        from sloshtray.threads import one_blas_thread

        def one_line(message, category, filename, lineno, file=None, line=None) -> None:
            print(f"{prefix}: warning: {message}", file=sys.stderr)

        with (
            warnings.catch_warnings(),
            one_blas_thread(),
            published_together(),
            memory_limit(args.max_memory * 1e9),
        ):
            warnings.showwarning = one_line
            return int(args.run(args) or 0)
    except SloshtrayError as exc:
        print(f"{prefix}: error: {exc}", file=sys.stderr)
    except OSError as exc:
        print(f"{prefix}: error: {_os_error_sentence(exc)}", file=sys.stderr)
    except MemoryError:
        print(
            f"{prefix}: error: not enough memory for this request; ask for fewer points, a coarser "
            "mesh or a shorter time.",
            file=sys.stderr,
        )
    except Terminated:
        print(f"{prefix}: terminated", file=sys.stderr)
        return TERMINATED
    return 2
