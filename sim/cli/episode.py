"""``sloshtray episode MODEL``: plan the maneuver, run it on a robot in MuJoCo, print the metrics.

The whole chain: MODEL (a container is identified first, cached) → the plan of ``sloshtray plan``
(default: the paper's 0.45 m in 1.6 s on the virtual tray, then a hold of three first-mode periods) →
mink IK of the container poses on ``--robot`` (default UR3e) → MuJoCo physics with the glass and its
pendulums → the flat metrics record (``--json``), the rerun recording (``--rrd``) and the joint
trajectory a controller can play (``--joints-out``, ``--urscript``; see
:mod:`~sloshtray.sim.robot.joint_export`). Nothing opens a window.
"""

from __future__ import annotations

import argparse
import sys
import time
from typing import TYPE_CHECKING

from sloshtray import defaults
from sloshtray.arguments import float_list, positive_float
from sloshtray.control.plan_options import (
    add_fastest_limits,
    add_plan_arguments,
    move_distance,
    plan_from_arguments,
)
from sloshtray.control.task import task_options
from sloshtray.defaults import RESIDUAL_PERIODS
from sloshtray.errors import InputError
from sloshtray.files import check_outputs, write_json
from sloshtray.sim.recording.live import (
    add_live_arguments,
    live_from_arguments,
    serve_until_interrupted,
)
from sloshtray.sim.robot.robot_options import add_robot_arguments, robot_from_arguments

if TYPE_CHECKING:  # the declarations stay light: MuJoCo, mink and rerun load when the command runs
    import numpy as np

    from sloshtray.control.planner import Plan
    from sloshtray.control.task.spatial_plan import SpatialPlan
    from sloshtray.control.task.task import Task
    from sloshtray.identification.geometry.container import Container
    from sloshtray.identification.pendulum_model import PendulumModel
    from sloshtray.sim.robot.description import RobotDescription
    from sloshtray.sim.robot.workspace import TaskPlacement

NAME = "episode"
HELP = "run the planned maneuver on a simulated robot arm (MuJoCo) and report the residual slosh"

_PRINTED = (
    ("method", "method", ""),
    ("residual_elevation_mm", "residual elevation", "mm"),
    ("peak_elevation_mm", "peak elevation (move)", "mm"),
    ("max_pitch", "max pitch", "rad"),
    ("max_tracking_error_mm", "max tracking error", "mm"),
    ("max_orientation_error_mrad", "max orientation error", "mrad"),
    ("max_joint_speed_ratio", "peak joint speed / {robot} limit", ""),
    ("max_torque_ratio", "peak joint torque / {robot} limit", ""),
    ("embedding_rms", "MuJoCo vs linear model (RMS)", ""),
    ("physics_real_time_factor", "real-time factor, physics", "x"),
    ("real_time_factor", "real-time factor, with IK", "x"),
)


def add_task_arguments(parser: argparse.ArgumentParser) -> None:
    """MODEL, the plan options of ``sloshtray plan``, the robot, the task line and the glass."""
    parser.add_argument("model", metavar="MODEL", help="container preset/file or model JSON")
    add_plan_arguments(parser)
    add_robot_arguments(parser)
    parser.add_argument("--hold", type=float, default=None, help="[s] rest after the move")
    parser.add_argument(
        "--start",
        type=float_list,
        default=None,
        help="x,y,z of the container origin at the start [m], robot base frame (default: the "
        "robot's task line)",
    )
    parser.add_argument("--direction", type=float_list, default=None, help="x,y of the motion")
    parser.add_argument("--wall-thickness", type=float, default=defaults.WALL_THICKNESS)
    task_options.add_task_arguments(parser, with_start=False)
    add_fastest_limits(parser, "a task of 'fastest = true'")
    parser.add_argument(
        "--trajectory",
        metavar="CSV",
        help="drive this container trajectory with its own timing instead of a plan "
        "(t_s,x_m,y_m,z_m,qx,qy,qz,qw, as replay reads; from --start)",
    )


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """The task arguments, physics and outputs."""
    add_task_arguments(parser)
    parser.add_argument(
        "--physics-rate",
        type=float,
        default=defaults.PHYSICS_RATE,
        help=f"physics rate [Hz] ({defaults.PHYSICS_RATE:g})",
    )
    parser.add_argument(
        "--damping", type=float_list, default=None, help="ζ per pendulum, comma list"
    )
    parser.add_argument(
        "--no-feedforward",
        action="store_true",
        help="servos with velocity feed-forward only (no model-based torque feed-forward)",
    )
    parser.add_argument(
        "--max-tracking-error",
        type=positive_float,
        default=1.0,
        metavar="MM",
        help="exit status 3 when the container strays further from the plan [mm] (1); also when "
        "the joint torques saturate",
    )
    parser.add_argument("--rrd", metavar="FILE", help="write the rerun recording")
    add_live_arguments(parser)
    parser.add_argument("--json", metavar="FILE", help="write the metrics as one flat JSON record")
    parser.add_argument(
        "--joints-out",
        metavar="FILE",
        help="write the joint trajectory: .csv, .json (ROS 2 JointTrajectory) or .script",
    )
    parser.add_argument(
        "--urscript", metavar="FILE", help="write a URScript program playing it (UR arms)"
    )


def check_export_outputs(args: argparse.Namespace, robot: RobotDescription) -> None:
    """--joints-out and --urscript are usable for this robot (before any work)."""
    from sloshtray.sim.robot.joint_export import check_export_path

    if args.joints_out:
        check_export_path(args.joints_out, robot)
    if args.urscript:
        if not args.urscript.endswith(".script"):
            raise InputError(f"--urscript {args.urscript!r} must end in .script.")
        check_export_path(args.urscript, robot)


def prepare_task(
    args: argparse.Namespace, robot: RobotDescription
) -> tuple[PendulumModel, Container, TaskPlacement | None, Plan | SpatialPlan]:
    """The model, its glass, the task line on ``robot`` and the plan the arguments ask for; for a task
    in 3-D (--task, --goal, --path) no line (its poses are in ``robot``'s base frame) and its plan,
    after the check that ``robot`` reaches the whole path."""
    from sloshtray.control.slosh_measures import residual_window as window_of
    from sloshtray.identification.model_source import container_of, load_model, require_axisymmetric
    from sloshtray.sim.cli.task_plan import plan_requested_task
    from sloshtray.sim.robot.task_reach import check_task_reach
    from sloshtray.sim.robot.workspace import TaskPlacement

    task = task_options.task_from_arguments(args)
    model = load_model(args.model)
    if model.elevation is None:
        raise InputError(
            f"The model {args.model!r} has no field 'elevation_output', which the episode needs to "
            "report the slosh in mm; identify the container again (sloshtray identify)."
        )
    residual_window = window_of(model)
    if args.hold is not None and not args.hold >= residual_window:
        raise InputError(
            f"--hold {args.hold:g} s is shorter than the {RESIDUAL_PERIODS} first-mode periods "
            f"({residual_window:.3g} s) over which the residual slosh is measured."
        )
    container = container_of(model, args.model, "the episode needs for the glass")
    require_axisymmetric(container, "The episode needs")
    if args.trajectory is not None:
        return model, container, None, given_trajectory(args, robot, model, task)
    if task is not None:
        if args.direction is not None:
            raise InputError("--direction is for the straight line; a task gives its own path.")
        check_task_reach(task, robot)
        options = {
            "tray_mass": args.tray_mass,
            "pivot_height": args.pivot_height,
            "control_modes": args.control_modes,
        }
        plan, bound = plan_requested_task(
            args, model, task, options, robot, hold=args.hold, control_rate=args.sample_rate
        )
        if bound is not None:
            duration = plan.summary["duration"]
            print(f"fastest {args.method} task: {duration:.4g} s, bounded by {bound.describe()}")
        return model, container, None, plan
    placement = TaskPlacement.from_options(
        args.start, args.direction, move_distance(args), robot=robot
    )
    plan = plan_from_arguments(
        model,
        args,
        direction=placement.direction[:2],
        hold=args.hold,
    )
    return model, container, placement, plan


def given_trajectory(
    args: argparse.Namespace, robot: RobotDescription, model: PendulumModel, task: Task | None
) -> SpatialPlan:
    """--trajectory: the file's motion with its own timing from --start (default: the robot's task
    start); it gives its own path and timing, so no task, --duration or --direction with it."""
    from sloshtray.sim.episode.given_trajectory import trajectory_plan
    from sloshtray.sim.robot.workspace import TaskPlacement

    if task is not None or args.duration is not None or args.direction is not None:
        raise InputError(
            "--trajectory gives its own path and timing; leave out --task, --goal, --path, "
            "--duration and --direction."
        )
    start = TaskPlacement.from_options(args.start, robot=robot).start
    return trajectory_plan(model, args.trajectory, start, hold=args.hold)


def write_joint_files(
    args: argparse.Namespace,
    robot: RobotDescription,
    samples: tuple[np.ndarray, np.ndarray, np.ndarray],
    plan: Plan | SpatialPlan,
) -> None:
    """--joints-out and --urscript from the joint samples (t, q, qd): both are checked against the
    arm's limits before either is written."""
    from sloshtray.sim.robot.joint_export import build_export, write_export

    export = build_export(robot, *samples, {"model": args.model, "plan": plan.to_record()})
    paths = [p for p in (args.joints_out, args.urscript) if p]
    limits: dict[str, float] = {}
    for path in paths:
        limits = write_export(path, export, robot)
    print(
        f"joint trajectory written to {', '.join(paths)} ({export.t.size} samples; the first "
        f"{export.approach_seconds:.2f} s move from home, without the glass; peak speed "
        f"{limits['peak_speed_ratio']:.3f} of the limit)",
        file=sys.stderr,
    )


def run(args: argparse.Namespace) -> int:
    """Plan, simulate, print the figures and write the requested files."""
    from sloshtray.control.task.spatial_plan import SpatialPlan
    from sloshtray.sim.episode.glass_part import GlassOptions
    from sloshtray.sim.episode.run import EpisodeOptions, run_episode
    from sloshtray.sim.recording.write import write_episode_recording

    check_outputs(
        {
            "--rrd": args.rrd,
            "--json": args.json,
            "--joints-out": args.joints_out,
            "--urscript": args.urscript,
        },
        {"MODEL": args.model, "--trajectory": args.trajectory},
    )
    live = live_from_arguments(args)
    started = time.perf_counter()
    robot = robot_from_arguments(args)
    check_export_outputs(args, robot)
    model, container, placement, plan = prepare_task(args, robot)
    if args.damping is not None and len(args.damping) != model.n_pendulums:
        raise InputError(
            f"--damping needs {model.n_pendulums} values (one per pendulum), got {args.damping}"
        )
    options = EpisodeOptions(
        physics_rate=args.physics_rate,
        damping_ratios=None if args.damping is None else tuple(args.damping),
        glass=GlassOptions(wall_thickness=args.wall_thickness),
        pose_rate=50.0 if args.rrd or live else 0.0,
        torque_feedforward=not args.no_feedforward,
    )
    result = run_episode(
        model, plan, container.rim_profile(), placement=placement, options=options, robot=robot
    )
    record = {"model": args.model, "container": container.name, **result.record}
    if isinstance(plan, SpatialPlan) and "fastest_bound" in plan.summary:
        record["fastest_bound"] = plan.summary["fastest_bound"]
    if args.joints_out or args.urscript:
        joints = result.joint_trajectory
        write_joint_files(args, robot, (joints.t, joints.q, joints.qd), plan)
    stream = None
    if args.rrd or live:
        recording_start = time.perf_counter()
        name = f"sloshtray episode {args.model} {plan.method}"
        stream = write_episode_recording(args.rrd, model, container, result, name=name, live=live)
        record["recording_seconds"] = time.perf_counter() - recording_start
    record["command_seconds"] = time.perf_counter() - started
    for key, label, unit in _PRINTED:
        value = record[key]
        text = value if isinstance(value, str) else f"{value:.4g} {unit}".rstrip()
        print(f"{label.format(robot=robot.label):<32} {text}")
    if "via_deviation_mm" in record:  # a task in 3-D
        print(f"{'container deviation from path':<32} {record['max_deviation_mm']:.4g} mm")
        for k, value in enumerate(record["via_deviation_mm"]):
            print(f"{f'  from via-point {k + 1}':<32} {value:.4g} mm")
    print(
        f"{'residual amplitude per pendulum':<32} "
        + ", ".join(f"{v:.3g}" for v in record["residual_rad"])
        + " rad"
    )
    if args.json:
        write_json(args.json, record, schema="sloshtray.episode/1")
    if args.rrd:
        print(f"recording written to {args.rrd}", file=sys.stderr)
    status = _checked(record, args.max_tracking_error, robot.label)
    serve_until_interrupted(live, stream)
    return status


FAILED_CHECKS = 3
"""Exit status of an episode that ran but did not do what was asked (saturated, off track)."""


def _checked(record: dict, max_tracking_error: float, robot_label: str) -> int:
    """0, or FAILED_CHECKS after one sentence per failed check: the joint torques saturated (the
    servos could not follow the plan), the arm's collision capsules met (itself or the table), or the
    container strayed beyond --max-tracking-error."""
    failures = []
    if record["max_torque_ratio"] >= 1:  # the servos clip at the limit: 1 is saturation
        failures.append(
            f"the joint torques saturate (peak {record['max_torque_ratio']:.3g} x the {robot_label}'s limit)"
        )
    if record["arm_contact_seconds"] > 0:
        failures.append(
            f"the {robot_label} touched itself or the table for {record['arm_contact_seconds']:.3g} s"
        )
    if record["max_tracking_error_mm"] > max_tracking_error:
        failures.append(
            f"the tracking error {record['max_tracking_error_mm']:.3g} mm exceeds "
            f"--max-tracking-error {max_tracking_error:g} mm"
        )
    for failure in failures:
        print(f"sloshtray episode: failed: {failure}; the plan is not feasible.", file=sys.stderr)
    return FAILED_CHECKS if failures else 0
