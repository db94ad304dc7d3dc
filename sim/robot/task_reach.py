"""Can the robot (default UR3e) serve a task? Its reach along the whole 3-D path, and its limits for
``--fastest``.

:func:`check_task_reach` solves the IK at rest (container upright, at the task's yaw) at points along
the path, from ``home``'s arm configuration turned towards the start, and refuses the first point out
of reach in one sentence. A planned task is judged as the episode runs it (mink IK along the 3-D poses
at the joint speed limits, joint torques by inverse dynamics) by the straight line's
:class:`~sloshtray.sim.robot.feasibility.RobotFeasibility` (``for_model``), which takes a task's world
poses as they are.
"""

from __future__ import annotations

import mujoco
import numpy as np

from sloshtray.control.task.task import Task
from sloshtray.errors import InputError
from sloshtray.sim.robot.description import RobotDescription, load_robot
from sloshtray.sim.robot.ik_model import build_ik_model, robot_label
from sloshtray.sim.robot.ik_start import solve_start_configuration
from sloshtray.sim.robot.seeds import task_seed
from sloshtray.sim.robot.workspace import DEFAULT_TOOL_POSITION, DEFAULT_TOOL_ROTATION

_REACH_SAMPLES = 13


def yaw_rotation(yaw: float) -> np.ndarray:
    """Rz(ψ) (3, 3): the container upright, turned by ψ about its axis."""
    c, s = np.cos(yaw), np.sin(yaw)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def check_task_reach(
    task: Task, robot: RobotDescription | None = None, ik_model: mujoco.MjModel | None = None
) -> np.ndarray:
    """Joint angles (n,) at the task's start; InputError naming the first point out of ``robot``'s
    reach (default: the UR3e; the task's points are in its base frame).

    The arm starts from :func:`task_seed` of the start and follows the path on that configuration;
    ``ik_model`` defaults to the glass's default tool mount on ``robot``.
    """
    robot = robot or load_robot()
    if ik_model is None:
        ik_model = build_ik_model(DEFAULT_TOOL_POSITION, DEFAULT_TOOL_ROTATION, robot)
    q = task_seed(robot.home, task.start)
    q_start = q
    fractions = np.linspace(0.0, 1.0, _REACH_SAMPLES)
    points = task.path.derivatives(fractions, 1)[0]
    yaw0 = 0.0 if task.yaw is None else task.yaw[0]
    for index, (fraction, point) in enumerate(zip(fractions, points, strict=True)):
        rotation = yaw_rotation(yaw0 + fraction * task.turn)
        try:
            q = solve_start_configuration(ik_model, point, rotation, q, tolerance=1e-6)
        except InputError:
            where = "start" if index == 0 else "goal" if index == fractions.size - 1 else "path"
            raise InputError(
                f"The task's {where} point ({point[0]:.3f}, {point[1]:.3f}, {point[2]:.3f}) m is out "
                f"of the {robot_label(ik_model)}'s reach with the glass upright; move the task "
                "closer to the base."
            ) from None
        if index == 0:
            q_start = q
    return q_start
