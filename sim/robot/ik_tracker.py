"""Joint trajectories of a robot arm that move a rigid tool along a pose trajectory (mink differential IK).

The IK works on its own kinematic model, :func:`~sloshtray.sim.robot.ik_model.build_ik_model`: the arm of a
:class:`~sloshtray.sim.robot.description.RobotDescription` (its driven joints only) plus a ``tool_site``
rigidly fixed to the flange. It never sees the glass's pendulum joints. Each trajectory sample is solved
by a few IK iterations from the previous sample's joints, with these limits and tasks:

- mink's ``ConfigurationLimit``: the joint position ranges of the MJCF;
- :class:`~sloshtray.sim.robot.ik_tasks.SampleVelocityLimit`, a mink ``VelocityLimit`` at the arm's speed limits that bounds the total
  change over all iterations of a sample, |q_k − q_{k−1}| ≤ v_max·dt. (mink's own ``VelocityLimit``
  bounds one solve step only; several iterations per sample could then exceed a limit unnoticed.)
- for a redundant arm (more than six joints), a weak mink ``PostureTask`` holding the start
  configuration beside the tool task while tracking, so the self-motion does not drift (the static
  solves, converged to 1e-9, take the tool task alone: their damped least-squares steps from the seed
  add no self-motion).

A target the tool cannot follow within the tolerances raises :class:`InputError` that names the joint
(speed or position limit) or the unreachable target, and the time.
"""

from __future__ import annotations

import mink
import mujoco
import numpy as np
import numpy.typing as npt

from sloshtray.errors import InputError
from sloshtray.rotations import rotation_angle
from sloshtray.sim.robot.ik_model import (
    TOOL_SITE,
    format_vector,
    joint_names,
    joint_speed_limits,
    limit_note,
    robot_label,
)
from sloshtray.sim.robot.ik_start import solve_start_configuration
from sloshtray.sim.robot.ik_tasks import SOLVER, SampleVelocityLimit, se3, tool_tasks
from sloshtray.sim.robot.joint_trajectory import JointTrajectory, check_tool_targets


def track_tool_trajectory(
    ik_model: mujoco.MjModel,
    positions: npt.ArrayLike,
    rotations: npt.ArrayLike,
    dt: float,
    q_start: npt.ArrayLike,
    iterations: int = 2,
    position_tolerance: float = 1e-4,
    orientation_tolerance: float = 1e-3,
) -> JointTrajectory:
    """Joint trajectory that moves the tool site along sampled target poses.

    Args:
        ik_model: Model from :func:`~sloshtray.sim.robot.ik_model.build_ik_model`.
        positions: Target tool positions in the world, (T, 3) [m], one every ``dt``.
        rotations: Target tool orientations (tool-to-world), (T, 3, 3).
        dt: Sample period [s].
        q_start: Joint angles at (or near) the first target, (n,) [rad]; the first sample is solved to
            convergence from them (see :func:`solve_start_configuration`).
        iterations: IK iterations per sample.
        position_tolerance: Largest accepted tool position error [m].
        orientation_tolerance: Largest accepted tool orientation error [rad].

    Raises:
        InputError: A target is out of reach, or following it would exceed a joint's speed or
            position limit; the message names the joint and the time.
    """
    target_positions, target_rotations = check_tool_targets(positions, rotations, dt)
    count = target_positions.shape[0]
    if iterations < 1:
        raise InputError(f"iterations must be at least 1, got {iterations!r}.")
    max_speed = joint_speed_limits(ik_model)
    q = np.empty((count, ik_model.nq))
    achieved_positions = np.empty((count, 3))
    achieved_rotations = np.empty((count, 3, 3))
    position_errors = np.empty(count)
    orientation_errors = np.empty(count)

    q[0] = solve_start_configuration(ik_model, target_positions[0], target_rotations[0], q_start)
    configuration = mink.Configuration(ik_model, q[0])
    tasks = tool_tasks(ik_model, target_positions[0], target_rotations[0], q[0])
    task = tasks[0]
    step_limit = SampleVelocityLimit(ik_model, max_speed)
    limits = [mink.ConfigurationLimit(ik_model), step_limit]
    site = ik_model.site(TOOL_SITE).id
    for k in range(count):
        if k > 0:
            task.set_target(se3(target_positions[k], target_rotations[k]))
            step_limit.anchor = q[k - 1]
            for _ in range(iterations):
                velocity = mink.solve_ik(configuration, tasks, dt, SOLVER, limits=limits)
                configuration.integrate_inplace(velocity, dt)
            q[k] = configuration.q
        achieved_positions[k] = configuration.data.site_xpos[site]
        achieved_rotations[k] = configuration.data.site_xmat[site].reshape(3, 3)
        position_errors[k] = np.linalg.norm(achieved_positions[k] - target_positions[k])
        orientation_errors[k] = rotation_angle(target_rotations[k], achieved_rotations[k])
        if position_errors[k] > position_tolerance or orientation_errors[k] > orientation_tolerance:
            raise InputError(
                _tracking_failure(
                    ik_model, q[: k + 1], dt, target_positions[k], target_rotations[k]
                )
            )
    qd = np.gradient(q, dt, axis=0)
    return JointTrajectory(
        t=dt * np.arange(count),
        q=q,
        qd=qd,
        tool_positions=achieved_positions,
        tool_rotations=achieved_rotations,
        max_position_error=float(position_errors.max()),
        max_orientation_error=float(orientation_errors.max()),
        peak_speed_ratio=np.abs(qd).max(axis=0) / max_speed,
    )


def _tracking_failure(
    ik_model: mujoco.MjModel,
    q: np.ndarray,
    dt: float,
    target_position: np.ndarray,
    target_rotation: np.ndarray,
) -> str:
    """One sentence on why the last sample of q (k + 1 rows) missed its target.

    Out of reach if a static solve from the previous joints cannot reach the target either; otherwise
    the joint whose speed bound became active first in the run of speed-bound samples ending at k
    (the lag builds up from there), or the joint at a position limit.
    """
    k = len(q) - 1
    try:
        solve_start_configuration(ik_model, target_position, target_rotation, q[k - 1], 1e-6)
    except InputError:
        return (
            f"The tool target at t = {k * dt:.3f} s, position {format_vector(target_position)} m, "
            f"is out of the {robot_label(ik_model)}'s reach{limit_note(ik_model, q[k])}."
        )
    max_speed = joint_speed_limits(ik_model)
    ratios = np.abs(np.diff(q, axis=0)) / (max_speed * dt)  # row j: sample j + 1
    bound = ratios.max(axis=1) > 1.0 - 1e-6
    if bound[-1]:
        first = k - 1
        while first > 0 and bound[first - 1]:
            first -= 1
        joint = int(np.argmax(ratios[first]))
        return (
            f"Following the tool target would exceed the speed limit of {joint_names(ik_model)[joint]} "
            f"({max_speed[joint]:.3f} rad/s) at t = {(first + 1) * dt:.3f} s."
        )
    note = limit_note(ik_model, q[k])
    return f"The tool target at t = {k * dt:.3f} s cannot be followed{note or ' from the previous pose'}."
