"""``sloshtray plan MODEL``: plan a rest-to-rest move, print its figures, write CSV / JSON / plot.

Prints L_T, the peak pitch and acceleration and the residual of every mode (linear check on the full
model); ``--compare`` plans every method and tabulates them; ``--fastest`` finds the shortest
duration within --max-pitch, --max-acceleration and the joint speed and torque limits of the robot (--robot, default UR3e)
carrying the glass on the default task line (:class:`~sloshtray.sim.robot.feasibility.RobotFeasibility`,
judged at the episode's 500 Hz control rate; ``--no-robot-limits`` leaves the robot out), and prints
the limit that bounds it. Everything is computed before any file is written, and every file is written
atomically, so a bad request leaves no output behind.
"""

from __future__ import annotations

import argparse
from collections.abc import Sequence
from dataclasses import asdict, replace
from typing import TYPE_CHECKING, Any

from sloshtray.control.plan_options import (
    add_fastest_limits,
    add_plan_arguments,
    move_duration,
    plan_options,
)
from sloshtray.control.task.task_options import add_task_arguments, task_from_arguments
from sloshtray.defaults import METHODS
from sloshtray.errors import InputError
from sloshtray.files import check_outputs, check_plot_path, write_json
from sloshtray.sim.robot.robot_options import add_robot_arguments

if TYPE_CHECKING:  # the declarations stay light: the planner is imported when the command runs
    from sloshtray.control.plan_limits import PlanCheck
    from sloshtray.control.planner import Plan
    from sloshtray.identification.pendulum_model import PendulumModel

NAME = "plan"
HELP = "plan a slosh-free rest-to-rest move (virtual tray, or a baseline) and check it"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """MODEL, the plan options and the limits of --fastest."""
    parser.add_argument("model", metavar="MODEL", help="model JSON, or container preset/file")
    add_plan_arguments(
        parser,
        fastest_help="shortest duration within --max-pitch/--max-acceleration and the robot's "
        "joint speed and torque limits",
    )
    add_fastest_limits(parser)
    parser.add_argument(
        "--no-robot-limits",
        action="store_true",
        help="--fastest without the robot's joint speed and torque limits (plan only)",
    )
    add_robot_arguments(parser)
    parser.add_argument("--out", metavar="FILE", help="write the trajectory CSV")
    parser.add_argument(
        "--json", metavar="FILE", help="write the summary JSON (a list with --compare)"
    )
    parser.add_argument("--plot", metavar="FILE", help="plot the plan (all methods with --compare)")
    parser.add_argument("--compare", action="store_true", help="plan and tabulate every method")
    add_task_arguments(parser, with_start=True)


def _shape_options(args: argparse.Namespace) -> dict[str, Any]:
    """The plan options but the method, the duration (each method gets its own with --fastest)
    and the sample rate."""
    options = plan_options(args)
    del options["method"], options["duration"], options["sample_rate"]
    return options


def _task_options(args: argparse.Namespace) -> dict[str, Any]:
    """The plan options a task takes (its path and timing come from the task)."""
    options = _shape_options(args)
    del options["distance"]
    return options


def _robot_check(args: argparse.Namespace, model: PendulumModel) -> PlanCheck:
    """The robot's joint speed and torque limits with this glass (MuJoCo is loaded only here)."""
    from sloshtray.sim.robot.feasibility import RobotFeasibility
    from sloshtray.sim.robot.robot_options import robot_from_arguments

    return RobotFeasibility.for_model(args.model, model, robot_from_arguments(args))


def _format(values: Sequence[float] | None) -> str:
    return "-" if values is None else " ".join(f"{v:9.2e}" for v in values)


def _print_plan(plan: Plan) -> None:
    s = plan.summary
    length = "-" if plan.tray_length is None else f"{plan.tray_length * 1e3:.3f} mm"
    print(f"method            {s.method}")
    print(f"tray length L_T   {length}")
    if s.hautus_residual is not None:
        print(f"Hautus test       residual {s.hautus_residual:.1e}, margin {s.hautus_margin:.3g}")
    print(f"duration          {s.duration:.4g} s for {s.distance:.4g} m")
    print(f"max pitch         {s.max_pitch:.4f} rad")
    print(f"max acceleration  {s.max_acceleration:.3f} m/s^2")
    print(f"peak [rad]        {_format(s.peak_rad)}")
    print(f"residual [rad]    {_format(s.residual_rad)}")
    left_out = (0 if s.residual_rad is None else len(s.residual_rad)) - s.control_modes
    if s.method == "tray" and left_out > 0:
        print(f"                  (the last {left_out} mode(s) are not in the controller)")
    if s.residual_elevation_mm is not None:
        print(
            f"elevation [mm]    peak {s.peak_elevation_mm:.3g}, residual {s.residual_elevation_mm:.3g}"
        )


def _print_table(plans: list[Plan]) -> None:
    print(
        f"{'method':13} {'L_T [mm]':>9} {'T [s]':>6} {'pitch [rad]':>11} {'acc [m/s2]':>10} "
        f"{'resid. elev. [mm]':>17}  residual amplitude per mode [rad]"
    )
    for plan in plans:
        s = plan.summary
        length = "-" if plan.tray_length is None else f"{plan.tray_length * 1e3:.3f}"
        eta = "-" if s.residual_elevation_mm is None else f"{s.residual_elevation_mm:.3e}"
        print(
            f"{s.method:13} {length:>9} {s.duration:6.3f} {s.max_pitch:11.4f} "
            f"{s.max_acceleration:10.3f} {eta:>17}  {_format(s.residual_rad)}"
        )


def run(args: argparse.Namespace) -> int:
    """Plan (all methods with --compare), print, then write the requested files."""
    from sloshtray.control.plan_limits import fastest_plan, warn_beyond_linear
    from sloshtray.control.planner import plan_maneuver
    from sloshtray.identification.model_source import load_model

    check_outputs(
        {"--out": args.out, "--json": args.json, "--plot": args.plot}, {"MODEL": args.model}
    )
    check_plot_path("--plot", args.plot)
    task = task_from_arguments(args)
    model = load_model(args.model)
    if task is not None:
        if args.compare or args.plot:
            raise InputError("--compare and --plot are for the straight line, not for a task.")
        from sloshtray.sim.cli.task_plan import run_task_plan

        return run_task_plan(args, model, task, _task_options(args))
    methods = METHODS if args.compare else (args.method,)
    options = _shape_options(args)
    check = _robot_check(args, model) if args.fastest and not args.no_robot_limits else None
    plans, bounds = [], []
    for method in methods:
        duration = move_duration(args)
        if args.fastest:
            duration, bound = fastest_plan(
                model,
                method,
                max_pitch=args.max_pitch,
                max_acceleration=args.max_acceleration,
                max_residual=args.max_residual,
                sample_rate=args.sample_rate,
                check=check,
                **options,
            )
            bounds.append(bound)
        plan = plan_maneuver(
            model, method=method, duration=duration, sample_rate=args.sample_rate, **options
        )
        if args.fastest:
            plan = replace(plan, summary=replace(plan.summary, fastest_bound=asdict(bound)))
        plans.append(plan)
    main = plans[methods.index(args.method)]
    if not args.fastest:
        warn_beyond_linear(main.summary.peak_rad, args.max_pitch)
    if args.compare:
        _print_table(plans)
    else:
        _print_plan(main)
    for method, bound in zip(methods, bounds, strict=False):
        print(f"fastest {method:13} bounded by {bound.describe()}")
    if args.plot:
        from sloshtray.control.plan_plot import plot_comparison, plot_plan

        if args.compare:
            plot_comparison(model, plans, args.plot)
        else:
            plot_plan(model, main, args.plot)
    if args.out:
        main.trajectory.write_csv(args.out)
    if args.json:
        if args.compare:
            record = {"plans": [p.to_record() for p in plans]}
            write_json(args.json, record, schema="sloshtray.plan-comparison/1")
        else:
            write_json(args.json, main.to_record(), schema="sloshtray.plan/1")
    return 0
