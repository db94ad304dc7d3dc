"""``sloshtray plan MODEL``: plan a rest-to-rest move, print its figures, write CSV / JSON / plot.

Prints L_T, the peak pitch and acceleration and the residual of every mode (linear check on the full
model); ``--compare`` plans every method and tabulates them. Everything is computed before any file
is written, and every file is written atomically, so a bad request leaves no output behind.
"""

from __future__ import annotations

import argparse
import json
import math
from typing import Any

from sloshtray.identification.files import atomic_output
from sloshtray.identification.model_source import load_model
from sloshtray.identification.pendulum_model import PendulumModel

from .maneuvers import METHODS
from .planner import Plan, fastest_duration, plan_maneuver

NAME = "plan"
HELP = "plan a slosh-free rest-to-rest move (virtual tray, or a baseline) and check it"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """MODEL and the plan options."""
    parser.add_argument("model", metavar="MODEL", help="model JSON, or container preset/file")
    parser.add_argument("--method", choices=METHODS, default="tray", help="planning method (tray)")
    parser.add_argument("--distance", type=float, default=0.45, help="move length [m] (0.45)")
    timing = parser.add_mutually_exclusive_group()
    timing.add_argument("--duration", type=float, default=1.6, help="move duration [s] (1.6)")
    timing.add_argument(
        "--fastest",
        action="store_true",
        help="shortest duration within --max-pitch/--max-acceleration",
    )
    parser.add_argument("--max-pitch", type=float, default=0.35, help="limit for --fastest [rad]")
    parser.add_argument(
        "--max-acceleration", type=float, default=5.0, help="limit for --fastest [m/s^2]"
    )
    parser.add_argument("--tray-mass", type=float, default=0.3, help="virtual tray mass m_T [kg]")
    parser.add_argument("--pivot-height", type=float, default=0.234, help="pivot height L_P [m]")
    parser.add_argument("--control-modes", type=int, default=2, help="N', modes the plan knows (2)")
    parser.add_argument("--sample-rate", type=float, default=1000.0, help="samples per second")
    parser.add_argument("--out", metavar="FILE", help="write the trajectory CSV")
    parser.add_argument(
        "--json", metavar="FILE", help="write the summary JSON (a list with --compare)"
    )
    parser.add_argument("--plot", metavar="FILE", help="plot the plan (all methods with --compare)")
    parser.add_argument("--compare", action="store_true", help="plan and tabulate every method")


def _options(args: argparse.Namespace) -> dict[str, Any]:
    return {
        "distance": args.distance,
        "tray_mass": args.tray_mass,
        "pivot_height": args.pivot_height,
        "control_modes": args.control_modes,
        "sample_rate": args.sample_rate,
    }


def _duration(model: PendulumModel, method: str, args: argparse.Namespace) -> float:
    if not args.fastest:
        return args.duration
    options = _options(args)
    distance = options.pop("distance")
    return fastest_duration(
        model,
        distance,
        method=method,
        max_pitch=args.max_pitch,
        max_acceleration=args.max_acceleration,
        **options,
    )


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
    model = load_model(args.model)
    methods = METHODS if args.compare else (args.method,)
    plans = [
        plan_maneuver(model, method=m, duration=_duration(model, m, args), **_options(args))
        for m in methods
    ]
    main = plans[methods.index(args.method)]
    if args.compare:
        _print_table(plans)
    else:
        _print_plan(main)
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
