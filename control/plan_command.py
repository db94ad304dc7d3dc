"""``sloshtray plan MODEL``: plan a rest-to-rest move, print its figures, write CSV / JSON / plot.

Prints L_T, the peak pitch and acceleration and the residual of every mode (linear check on the full
model); ``--compare`` plans every method and tabulates them; ``--fastest`` also prints the limit
that bounds the duration. :func:`run_plan` takes a further limit for --fastest (``sim`` adds the
robot's). Everything is computed before any file is written, and every file is written
atomically, so a bad request leaves no output behind.
"""

from __future__ import annotations

import argparse
import json
import math
from collections.abc import Callable
from dataclasses import asdict, dataclass
from typing import Any, Protocol

from sloshtray.identification.files import atomic_output, check_output_paths
from sloshtray.identification.model_source import load_model
from sloshtray.identification.pendulum_model import PendulumModel

from .maneuvers import METHODS
from .plan_options import add_plan_arguments, plan_options
from .planner import Plan, fastest_duration, plan_maneuver

NAME = "plan"
HELP = "plan a slosh-free rest-to-rest move (virtual tray, or a baseline) and check it"


@dataclass(frozen=True)
class LimitUse:
    """How much of one limit a plan uses: its peak ``value`` against ``limit`` [``unit``]."""

    name: str
    value: float
    limit: float
    unit: str

    @property
    def ratio(self) -> float:
        """value / limit."""
        return self.value / self.limit

    def describe(self) -> str:
        """E.g. 'speed of shoulder_pan_joint 3.139 rad/s (0.999 of its limit 3.142)'."""
        return (
            f"{self.name} {self.value:.4g} {self.unit} "
            f"({self.ratio:.3f} of its limit {self.limit:.4g})"
        )


class PlanCheck(Protocol):
    """A further limit for ``--fastest`` (the robot's, in ``sim``): feasible(plan) and its use."""

    sample_rate: float  # [Hz] the plans it judges are sampled at this rate

    def __call__(self, plan: Plan) -> bool: ...

    def limit_uses(self, plan: Plan) -> list[LimitUse]: ...


def add_arguments(
    parser: argparse.ArgumentParser,
    fastest_help: str = "shortest duration within --max-pitch/--max-acceleration",
) -> None:
    """MODEL and the plan options (``fastest_help``: the help of --fastest)."""
    parser.add_argument("model", metavar="MODEL", help="model JSON, or container preset/file")
    add_plan_arguments(parser, fastest_help=fastest_help)
    parser.add_argument("--max-pitch", type=float, default=0.35, help="limit for --fastest [rad]")
    parser.add_argument(
        "--max-acceleration", type=float, default=5.0, help="limit for --fastest [m/s^2]"
    )
    parser.add_argument("--sample-rate", type=float, default=1000.0, help="samples per second")
    parser.add_argument("--out", metavar="FILE", help="write the trajectory CSV")
    parser.add_argument(
        "--json", metavar="FILE", help="write the summary JSON (a list with --compare)"
    )
    parser.add_argument("--plot", metavar="FILE", help="plot the plan (all methods with --compare)")
    parser.add_argument("--compare", action="store_true", help="plan and tabulate every method")


def _shape_options(args: argparse.Namespace) -> dict[str, Any]:
    """The plan options but the method and the duration (each method gets its own with --fastest)."""
    options = plan_options(args)
    del options["method"], options["duration"]
    return options


def fastest_plan_duration(
    model: PendulumModel,
    method: str,
    args: argparse.Namespace,
    check: PlanCheck | None = None,
) -> tuple[float, LimitUse]:
    """The shortest duration [s] of ``method`` within --max-pitch, --max-acceleration and ``check``,
    and the limit that bounds it (the one the fastest plan uses most of)."""
    options = _shape_options(args)
    distance = options.pop("distance")
    rate = args.sample_rate if check is None else check.sample_rate
    duration = fastest_duration(
        model,
        distance,
        method=method,
        max_pitch=args.max_pitch,
        max_acceleration=args.max_acceleration,
        feasible=check,
        sample_rate=rate,
        **options,
    )
    fastest = plan_maneuver(
        model,
        method=method,
        distance=distance,
        duration=duration,
        sample_rate=rate,
        hold=0.0,
        **options,
    )
    s = fastest.summary
    uses = [
        LimitUse("pitch", s["max_pitch"], args.max_pitch, "rad"),
        LimitUse("acceleration", s["max_acceleration"], args.max_acceleration, "m/s^2"),
    ]
    if check is not None:
        uses += check.limit_uses(fastest)
    return duration, max(uses, key=lambda use: use.ratio)


def _format(values: list[float] | None) -> str:
    return "-" if values is None else " ".join(f"{v:9.2e}" for v in values)


def _print_plan(plan: Plan) -> None:
    s = plan.summary
    length = "-" if plan.tray_length is None else f"{plan.tray_length * 1e3:.3f} mm"
    print(f"method            {s['method']}")
    print(f"tray length L_T   {length}")
    if "hautus_residual" in s:
        print(
            f"Hautus test       residual {s['hautus_residual']:.1e}, margin {s['hautus_margin']:.3g}"
        )
    print(f"duration          {s['duration']:.4g} s for {s['distance']:.4g} m")
    print(f"max pitch         {math.degrees(s['max_pitch']):.3f} deg")
    print(f"max acceleration  {s['max_acceleration']:.3f} m/s^2")
    print(f"peak [rad]        {_format(s['peak_rad'])}")
    print(f"residual [rad]    {_format(s['residual_rad'])}")
    left_out = len(s["residual_rad"] or []) - s["control_modes"]
    if s["method"] == "tray" and left_out > 0:
        print(f"                  (the last {left_out} mode(s) are not in the controller)")
    if s["residual_elevation_mm"] is not None:
        print(
            f"elevation [mm]    peak {s['peak_elevation_mm']:.3g}, residual {s['residual_elevation_mm']:.3g}"
        )


def _print_table(plans: list[Plan]) -> None:
    print(
        f"{'method':13} {'L_T [mm]':>9} {'T [s]':>6} {'pitch [deg]':>11} {'acc [m/s2]':>10} "
        f"{'resid. elev. [mm]':>17}  residual amplitude per mode [rad]"
    )
    for plan in plans:
        s = plan.summary
        length = "-" if plan.tray_length is None else f"{plan.tray_length * 1e3:.3f}"
        eta = "-" if s["residual_elevation_mm"] is None else f"{s['residual_elevation_mm']:.3e}"
        print(
            f"{s['method']:13} {length:>9} {s['duration']:6.3f} {math.degrees(s['max_pitch']):11.3f} "
            f"{s['max_acceleration']:10.3f} {eta:>17}  {_format(s['residual_rad'])}"
        )


def run(args: argparse.Namespace) -> int:
    """Plan (all methods with --compare), print, then write the requested files."""
    return run_plan(args)


def run_plan(
    args: argparse.Namespace, check_for: Callable[[PendulumModel], PlanCheck] | None = None
) -> int:
    """:func:`run` with a further limit for --fastest: ``check_for(model)`` (e.g. the robot's)."""
    check_output_paths(args.out, args.json, args.plot)
    model = load_model(args.model)
    methods = METHODS if args.compare else (args.method,)
    options = _shape_options(args)
    check = check_for(model) if args.fastest and check_for is not None else None
    plans, bounds = [], []
    for method in methods:
        duration = args.duration
        if args.fastest:
            duration, bound = fastest_plan_duration(model, method, args, check)
            bounds.append(bound)
        plan = plan_maneuver(
            model, method=method, duration=duration, sample_rate=args.sample_rate, **options
        )
        if args.fastest:
            plan.summary["fastest_bound"] = asdict(bound)
        plans.append(plan)
    main = plans[methods.index(args.method)]
    if args.compare:
        _print_table(plans)
    else:
        _print_plan(main)
    for method, bound in zip(methods, bounds, strict=False):
        print(f"fastest {method:13} bounded by {bound.describe()}")
    if args.plot:
        from .plan_plot import plot_comparison, plot_plan

        if args.compare:
            plot_comparison(model, plans, args.plot)
        else:
            plot_plan(model, main, args.plot)
    if args.out:
        main.trajectory.write_csv(args.out)
    if args.json:
        record = [p.summary for p in plans] if args.compare else main.summary
        with atomic_output(args.json) as handle:
            json.dump(record, handle, indent=2)
            handle.write("\n")
    return 0
