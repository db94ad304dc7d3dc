"""``sloshtray plan MODEL``: control's plan command, with the UR3e's limits in ``--fastest``.

The options, the printout and the files are those of :mod:`sloshtray.control.plan_command`; here
``--fastest`` also keeps the plan within the joint speed and torque limits of the UR3e carrying the
glass on the default task line (:class:`~sloshtray.sim.robot_feasibility.RobotFeasibility`, judged at
the episode's 500 Hz control rate), unless ``--no-robot-limits``. It prints which limit bounds the
duration: the pitch, the acceleration, or a joint's speed or torque, with its value.
"""

from __future__ import annotations

import argparse

from sloshtray.control import plan_command
from sloshtray.identification.container import load_container
from sloshtray.identification.errors import InputError
from sloshtray.identification.model_source import container_spec
from sloshtray.identification.pendulum_model import PendulumModel

NAME = plan_command.NAME
HELP = plan_command.HELP


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """The options of control's plan command, and --no-robot-limits."""
    plan_command.add_arguments(
        parser,
        fastest_help="shortest duration within --max-pitch/--max-acceleration and the UR3e's "
        "joint speed and torque limits",
    )
    parser.add_argument(
        "--no-robot-limits",
        action="store_true",
        help="--fastest without the UR3e's joint speed and torque limits (plan only)",
    )


def run(args: argparse.Namespace) -> int:
    """Control's plan command; --fastest with the robot's limits unless --no-robot-limits."""

    def robot_check(model: PendulumModel) -> plan_command.PlanCheck:
        from .robot_feasibility import RobotFeasibility  # MuJoCo is loaded only when needed

        needed_for = "--fastest needs for the robot's limits (or pass --no-robot-limits)"
        spec = container_spec(args.model, model.container, needed_for)
        container = load_container(spec)
        if container.kind != "axisymmetric":
            raise InputError(
                f"The robot limits need an axisymmetric glass; container {container.name!r} is a "
                f"{container.kind}: pass --no-robot-limits."
            )
        return RobotFeasibility(model, container.rim_profile())

    return plan_command.run_plan(args, None if args.no_robot_limits else robot_check)
