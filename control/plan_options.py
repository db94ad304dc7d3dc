"""The plan options every command that plans a move shares (``plan``, ``episode``, ``validate``, ...).

DESIGN.md's command line: ``[--distance 0.45] [--duration 1.6] [--tray-mass 0.3] [--pivot-height 0.234]
[--control-modes 2] [--method tray|…]``. :func:`add_plan_arguments` declares them once and
:func:`plan_from_arguments` turns them into a :class:`Plan`.
"""

from __future__ import annotations

import argparse
from typing import TYPE_CHECKING, Any

from sloshtray import defaults
from sloshtray.arguments import positive_float
from sloshtray.defaults import METHODS

if TYPE_CHECKING:  # light on purpose: every planning command's parser declares these options
    from sloshtray.control.planner import Plan
    from sloshtray.identification.pendulum_model import PendulumModel


def add_plan_arguments(
    parser: argparse.ArgumentParser,
    *,
    fastest_help: str | None = None,
    sample_rate: float = defaults.SAMPLE_RATE,
) -> None:
    """--method, --distance, --duration, --tray-mass, --pivot-height, --control-modes, --sample-rate.

    With ``fastest_help``, also ``--fastest`` (that help text), mutually exclusive with --duration;
    ``sample_rate`` is the default of --sample-rate.
    """
    d = defaults
    parser.add_argument(
        "--method", choices=METHODS, default=d.METHOD, help=f"planning method ({d.METHOD})"
    )
    parser.add_argument(
        "--distance", type=float, default=None, help=f"move length [m] ({d.DISTANCE:g})"
    )
    timing = parser.add_mutually_exclusive_group() if fastest_help else parser
    timing.add_argument(
        "--duration",
        type=float,
        default=None,
        help=f"move duration [s] ({d.DURATION:g}; with --task: the task's own)",
    )
    if fastest_help:
        timing.add_argument("--fastest", action="store_true", help=fastest_help)
    parser.add_argument(
        "--tray-mass", type=float, default=d.TRAY_MASS, help="virtual tray mass m_T [kg]"
    )
    parser.add_argument(
        "--pivot-height", type=float, default=d.PIVOT_HEIGHT, help="pivot height L_P [m]"
    )
    parser.add_argument(
        "--control-modes",
        type=int,
        default=d.CONTROL_MODES,
        help=f"N', modes the plan knows ({d.CONTROL_MODES})",
    )
    parser.add_argument(
        "--sample-rate",
        type=float,
        default=sample_rate,
        help=f"plan samples per second [Hz] ({sample_rate:g})",
    )


def add_fastest_limits(parser: argparse.ArgumentParser, applies_to: str = "--fastest") -> None:
    """--max-pitch, --max-acceleration and --max-residual: the limits of the fastest duration
    (``applies_to``)."""
    parser.add_argument(
        "--max-pitch",
        type=float,
        default=defaults.MAX_PITCH,
        help=f"limit for {applies_to} [rad] ({defaults.MAX_PITCH:g})",
    )
    parser.add_argument(
        "--max-acceleration",
        type=float,
        default=defaults.MAX_ACCELERATION,
        help=f"limit for {applies_to} [m/s^2] ({defaults.MAX_ACCELERATION:g})",
    )
    parser.add_argument(
        "--max-residual",
        type=positive_float,
        default=defaults.MAX_RESIDUAL,
        help=f"limit for {applies_to}: the linear check's residual wall elevation [mm] "
        f"({defaults.MAX_RESIDUAL:g}; --max-pitch also bounds the peak pendulum angle)",
    )


def move_duration(args: argparse.Namespace) -> float:
    """--duration as given, else the default (None tells a task to keep its own duration)."""
    return defaults.DURATION if args.duration is None else args.duration


def move_distance(args: argparse.Namespace) -> float:
    """--distance as given, else the default (None: not given, which a task requires)."""
    return defaults.DISTANCE if args.distance is None else args.distance


def plan_options(args: argparse.Namespace) -> dict[str, Any]:
    """The plan options of ``args`` as keyword arguments of :func:`plan_maneuver`."""
    return {
        "method": args.method,
        "distance": move_distance(args),
        "duration": move_duration(args),
        "tray_mass": args.tray_mass,
        "pivot_height": args.pivot_height,
        "control_modes": args.control_modes,
        "sample_rate": args.sample_rate,
    }


def plan_from_arguments(model: PendulumModel, args: argparse.Namespace, **extra: Any) -> Plan:
    """Plan the move the options ask for; ``extra`` keywords (e.g. hold, direction) pass through."""
    from sloshtray.control.planner import plan_maneuver

    return plan_maneuver(model, **plan_options(args), **extra)
