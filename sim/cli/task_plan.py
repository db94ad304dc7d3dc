"""``sloshtray plan MODEL --task FILE``: plan a task in 3-D, print its figures, write CSV / JSON.

Used by the ``plan`` command when a task is given (``--task`` or ``--goal``/``--path``): the task is
checked against the reach of --robot (default UR3e) (IK at rest along the whole path) unless ``--no-robot-limits``,
planned by :func:`~sloshtray.control.task.spatial_plan.plan_task` (``--fastest``: within the tilt,
acceleration, deviation and the robot's joint speed and torque limits along the 3-D path), printed,
and written (every file atomically, after all the work).
"""

from __future__ import annotations

import argparse
from dataclasses import asdict
from typing import TYPE_CHECKING

from sloshtray.control.plan_limits import LimitUse, warn_beyond_linear
from sloshtray.control.task.fastest import fastest_task
from sloshtray.control.task.spatial_plan import SpatialPlan, plan_task
from sloshtray.control.task.task import Task
from sloshtray.defaults import SAMPLE_RATE
from sloshtray.files import write_json
from sloshtray.identification.pendulum_model import PendulumModel

if TYPE_CHECKING:
    from sloshtray.sim.robot.description import RobotDescription


def _print(plan: SpatialPlan) -> None:
    s = plan.summary
    length = "-" if plan.tray_length is None else f"{plan.tray_length * 1e3:.3f} mm"
    rows = [
        ("task", s["task"]),
        ("method", s["method"]),
        ("tray length L_T", length),
        (
            "duration",
            f"{s['duration']:.4g} s along {s['path_length']:.4g} m, turn {s['turn']:.4g} rad",
        ),
        ("max tilt", f"{s['max_pitch']:.4f} rad"),
        ("max acceleration", f"{s['max_acceleration']:.3f} m/s^2"),
        (
            "deviation",
            f"{s['max_deviation_mm']:.3g} mm from the path (tolerance {s['tolerance_mm']:g} mm)",
        ),
    ]
    if s["via_deviation_mm"]:
        rows.append(
            ("via-points", ", ".join(f"{v:.3g}" for v in s["via_deviation_mm"]) + " mm off")
        )
    rows.append(("peak [rad]", " ".join(f"{v:9.2e}" for v in s["peak_rad"])))
    if s["residual_rad"] is not None:
        rows.append(("residual [rad]", " ".join(f"{v:9.2e}" for v in s["residual_rad"])))
        rows.append(("  constant g", " ".join(f"{v:9.2e}" for v in s["residual_rad_constant_g"])))
    if s["residual_elevation_mm"] is not None:
        rows.append(
            (
                "elevation [mm]",
                f"peak {s['peak_elevation_mm']:.3g}, residual {s['residual_elevation_mm']:.3g}"
                " (linear check in the design's tilt φ)",
            )
        )
    for label, value in rows:
        print(f"{label:<18}{value}")


def fastest_task_duration(
    args: argparse.Namespace,
    model: PendulumModel,
    task: Task,
    options: dict,
    robot: RobotDescription | None,
    control_rate: float = SAMPLE_RATE,
) -> tuple[float, LimitUse]:
    """The fastest duration of ``task`` within --max-pitch, --max-acceleration, its tolerance and,
    with ``robot``, that robot's joint speed and torque limits along the whole path (IK and inverse
    dynamics of the plan sampled at the episode's ``control_rate`` [Hz]); and the limit that bounds
    it."""
    check = None
    if robot is not None:
        from sloshtray.sim.robot.feasibility import RobotFeasibility

        check = RobotFeasibility.for_model(args.model, model, robot, control_rate)
    return fastest_task(
        model,
        task,
        method=args.method,
        max_pitch=args.max_pitch,
        max_acceleration=args.max_acceleration,
        max_residual=args.max_residual,
        check=check,
        limit_uses=None if check is None else check.limit_uses,
        sample_rate=args.sample_rate if check is None else check.sample_rate,
        **options,
    )


def plan_requested_task(
    args: argparse.Namespace,
    model: PendulumModel,
    task: Task,
    options: dict,
    robot: RobotDescription | None,
    *,
    hold: float | None = None,
    control_rate: float = SAMPLE_RATE,
) -> tuple[SpatialPlan, LimitUse | None]:
    """The plan of ``task`` by --method at --sample-rate, held ``hold`` s (None: the residual
    window), in the task's duration or, for ``fastest = true``, in the shortest within the limits
    (:func:`fastest_task_duration`, judged at ``control_rate`` [Hz]); and the limit that bounds
    it (None when not fastest), also in the summary's ``fastest_bound``."""
    duration, bound = task.duration, None
    if task.fastest:
        duration, bound = fastest_task_duration(args, model, task, options, robot, control_rate)
    plan = plan_task(
        model,
        task,
        method=args.method,
        duration=duration,
        sample_rate=args.sample_rate,
        hold=hold,
        **options,
    )
    if bound is not None:
        plan.summary["fastest_bound"] = asdict(bound)
    else:
        warn_beyond_linear(plan.summary["peak_rad"], args.max_pitch)
    return plan, bound


def run_task_plan(args: argparse.Namespace, model: PendulumModel, task: Task, options: dict) -> int:
    """Plan the task (fastest if asked), print, write the requested files."""
    robot = None
    if not args.no_robot_limits:
        from sloshtray.sim.robot.robot_options import robot_from_arguments
        from sloshtray.sim.robot.task_reach import check_task_reach

        robot = robot_from_arguments(args)
        check_task_reach(task, robot)
    plan, bound = plan_requested_task(args, model, task, options, robot)
    _print(plan)
    if bound is not None:
        print(f"fastest {args.method} bounded by {bound.describe()}")
    if args.out:
        plan.trajectory.write_csv(args.out)
    if args.json:
        write_json(args.json, plan.summary, schema="sloshtray.task-plan/1")
    return 0
