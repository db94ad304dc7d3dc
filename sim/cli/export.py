"""``sloshtray export MODEL FILE``: the joint trajectory of a planned move, for a real controller.

The task of ``sloshtray episode`` (same MODEL, plan, ``--robot`` and task-line options), solved by the
same mink IK but without the physics, written as CSV, ROS 2 ``trajectory_msgs/JointTrajectory`` JSON
or URScript (``.csv``, ``.json``, ``.script``; see :mod:`~sloshtray.sim.robot.joint_export`), with
``--urscript FILE`` besides for UR arms. Speeds beyond the export margin are refused before any file
is written.
"""

from __future__ import annotations

import argparse

from sloshtray.files import check_outputs
from sloshtray.sim.cli.episode import (
    add_task_arguments,
    check_export_outputs,
    prepare_task,
    write_joint_files,
)
from sloshtray.sim.robot.robot_options import robot_from_arguments

NAME = "export"
HELP = "write a planned move's joint trajectory (CSV, ROS 2 JSON, URScript) for a real arm"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """The task arguments of ``sloshtray episode``, the output FILE and --urscript."""
    add_task_arguments(parser)
    parser.add_argument(
        "joints_out", metavar="FILE", help=".csv, .json (ROS 2 JointTrajectory) or .script"
    )
    parser.add_argument(
        "--urscript", metavar="FILE", help="also write a URScript program (UR arms)"
    )


def run(args: argparse.Namespace) -> int:
    """Plan, solve the IK on the robot, check the limits, write the file(s)."""
    from sloshtray.sim.episode.glass_part import GlassOptions
    from sloshtray.sim.episode.run import EpisodeSetup

    check_outputs({"FILE": args.joints_out, "--urscript": args.urscript}, {"MODEL": args.model})
    robot = robot_from_arguments(args)
    check_export_outputs(args, robot)
    model, container, placement, plan = prepare_task(args, robot)
    setup = EpisodeSetup.build(
        model,
        container.rim_profile(),
        plan.sample_rate,
        GlassOptions(wall_thickness=args.wall_thickness),
        robot=robot,
    )
    _, _, joints, speed_ratio = setup.track(plan.trajectory, placement)
    write_joint_files(args, robot, (joints.t, joints.q, joints.qd), plan)
    print(f"peak joint speed / {robot.label} limit during the move: {speed_ratio:.4g}")
    return 0
