"""The task options every command that plans a task shares: ``--task FILE`` or the same as options.

``--task NAME|FILE`` reads a task file (see :mod:`.task`); ``--goal x,y,z`` (with ``--start``, and
optionally ``--via``, ``--yaw``) or ``--path FILE`` build the same task from options, timed by
``--duration`` (or ``--fastest``). ``--tolerance`` [m] overrides the task's deviation tolerance;
``--duration`` and ``--fastest`` override a task file's timing (its duration otherwise); ``--ramp F``
selects the cruise time law (speed ramps of that fraction of the duration each) for either.
"""

from __future__ import annotations

import argparse
import math
from dataclasses import replace
from pathlib import Path
from typing import TYPE_CHECKING, Any

from sloshtray.arguments import finite_float
from sloshtray.control.plan_options import move_duration
from sloshtray.errors import InputError

if TYPE_CHECKING:  # light on purpose: the plan command's parser declares these options
    from sloshtray.control.task.task import Task


def _numbers(text: str) -> list[float]:
    return [finite_float(v) for v in text.split(",")]


def _points(text: str) -> list[list[float]]:
    return [_numbers(point) for point in text.split(";")]


def add_task_arguments(parser: argparse.ArgumentParser, *, with_start: bool) -> None:
    """--task, --goal, --via, --yaw, --path, --tolerance (and --start when the command has none)."""
    group = parser.add_argument_group("task in 3-D (instead of the straight line)")
    group.add_argument(
        "--task", metavar="FILE", help="task preset (paper, martini, l-path, lift) or TOML file"
    )
    if with_start:
        group.add_argument(
            "--start", type=_numbers, default=None, help="x,y,z of the container at the start [m]"
        )
    group.add_argument("--goal", type=_numbers, help="x,y,z of the container at the goal [m]")
    group.add_argument("--via", type=_points, help="via-points x,y,z;x,y,z;... [m]")
    group.add_argument("--yaw", type=_numbers, help="yaw at start and goal, a,b [rad]")
    group.add_argument("--path", metavar="CSV", help="a sampled path t,x,y,z (geometry only)")
    group.add_argument(
        "--tolerance", type=float, help="deviation allowed from the path [m] (0.005)"
    )
    group.add_argument(
        "--ramp",
        type=float,
        help="cruise time law: speed ramps of this fraction of the duration (0-0.5]; "
        "default: one polynomial (29)",
    )


def task_from_arguments(args: argparse.Namespace) -> Task | None:
    """The task the options ask for, or None for the straight line of --distance."""
    fields: dict[str, Any] = {}
    for name in ("goal", "via", "yaw", "path", "tolerance", "ramp"):
        if getattr(args, name) is not None:
            fields[name] = getattr(args, name)
    tasked = args.task is not None or bool(fields.keys() - {"tolerance", "ramp"})
    if tasked and getattr(args, "distance", None) is not None:  # it was ignored
        raise InputError(
            f"--distance {args.distance:g} is the straight line's; a task's path sets its length."
        )
    if args.task is not None:
        if fields.keys() - {"tolerance", "ramp"} or getattr(args, "start", None) is not None:
            raise InputError(
                "Give the task either as --task FILE or as options (--start, --goal, --path, ...), "
                "not both."
            )
        from sloshtray.control.task.task import check_ramp, load_task

        task = load_task(args.task)
        if "tolerance" in fields:
            if not args.tolerance > 0:
                raise InputError(
                    f"--tolerance must be a positive length [m], not {args.tolerance!r}."
                )
            task = replace(task, tolerance=float(args.tolerance))
        if "ramp" in fields:
            task = replace(task, ramp=check_ramp("--ramp", args.ramp))
        if getattr(args, "fastest", False):
            return replace(task, duration=None, fastest=True)
        if args.duration is not None:
            if not (math.isfinite(args.duration) and args.duration > 0):
                raise InputError(f"--duration must be a positive time [s], not {args.duration!r}.")
            return replace(task, duration=float(args.duration), fastest=False)
        return task
    if not fields.keys() - {"tolerance", "ramp"}:
        for option in ("ramp", "tolerance"):  # the line would ignore them
            if option in fields:
                raise InputError(
                    f"--{option} is a task's; give --task FILE or --goal (or --path) with it."
                )
        return None
    if args.start is not None:
        fields["start"] = args.start
    if getattr(args, "fastest", False):
        fields["fastest"] = True
    else:
        fields["duration"] = move_duration(args)
    from sloshtray.control.task.task import task_from_mapping

    return task_from_mapping(fields, "options", Path.cwd())
