"""The static IK solve: joint angles that put the tool site at one pose, converged (mink, pseudo-time
steps at the joint speed limits from a seed, so the solution stays on the seed's arm configuration)."""

from __future__ import annotations

import mink
import mujoco
import numpy as np
import numpy.typing as npt

from sloshtray.errors import InputError
from sloshtray.rotations import rotation_angle
from sloshtray.sim.robot.ik_model import (
    TOOL_SITE,
    checked_rotation,
    format_vector,
    home,
    joint_names,
    joint_speed_limits,
    limit_note,
    robot_label,
)
from sloshtray.sim.robot.ik_tasks import SOLVER, tool_task
from sloshtray.sim.robot.joint_trajectory import tool_poses

# Pseudo-time step of the static solve: each iteration moves a joint by at most v_max * 0.05 s.
_START_STEP = 0.05
_START_MAX_ITERATIONS = 500


def solve_start_configuration(
    ik_model: mujoco.MjModel,
    position: npt.ArrayLike,
    rotation: npt.ArrayLike,
    q_seed: npt.ArrayLike | None = None,
    tolerance: float = 1e-9,
) -> np.ndarray:
    """Joint angles (n,) [rad] that put the tool site at a pose, converged to ``tolerance`` [m, rad].

    Starts from ``q_seed`` (default: home) and moves in pseudo-time steps at the joint speed limits, so the solution
    stays on the seed's arm configuration (elbow up/down, wrist flip). Raises :class:`InputError` when
    the pose is out of reach.
    """
    target_position, target_rotation = _checked_pose(position, rotation)
    seed = _checked_joints(ik_model, home(ik_model) if q_seed is None else q_seed, "q_seed")
    seed_position, seed_rotation = tool_poses(ik_model, seed[None])
    if (
        np.linalg.norm(seed_position[0] - target_position) < tolerance
        and rotation_angle(target_rotation, seed_rotation[0]) < tolerance
    ):
        return seed.copy()  # a seed at the pose already (a kept start solution) comes back as it is
    configuration = mink.Configuration(ik_model, seed)
    tasks = [tool_task(target_position, target_rotation)]  # exact: no posture bias
    limits = [
        mink.ConfigurationLimit(ik_model),
        mink.VelocityLimit(
            ik_model, dict(zip(joint_names(ik_model), joint_speed_limits(ik_model), strict=True))
        ),
    ]
    for _ in range(_START_MAX_ITERATIONS):
        velocity = mink.solve_ik(configuration, tasks, _START_STEP, SOLVER, limits=limits)
        configuration.integrate_inplace(velocity, _START_STEP)
        position_error, orientation_error = _tool_errors(
            configuration, target_position, target_rotation
        )
        if position_error < tolerance and orientation_error < tolerance:
            return configuration.q.copy()
    raise InputError(
        f"The tool pose at position {format_vector(target_position)} m is out of the {robot_label(ik_model)}'s reach "
        f"on the arm configuration of the seed {format_vector(seed)} rad (stopped at "
        f"{format_vector(configuration.q)} rad{limit_note(ik_model, configuration.q)}, "
        f"remaining error {position_error:.3g} m, {orientation_error:.3g} rad)."
    )


def _tool_errors(
    configuration: mink.Configuration, position: np.ndarray, rotation: np.ndarray
) -> tuple[float, float]:
    site = configuration.model.site(TOOL_SITE).id
    achieved = configuration.data.site_xmat[site].reshape(3, 3)
    position_error = float(np.linalg.norm(configuration.data.site_xpos[site] - position))
    return position_error, rotation_angle(rotation, achieved)


def _checked_pose(
    position: npt.ArrayLike, rotation: npt.ArrayLike
) -> tuple[np.ndarray, np.ndarray]:
    vector = np.asarray(position, dtype=float)
    if vector.shape != (3,) or not np.all(np.isfinite(vector)):
        raise InputError(f"position must be 3 finite numbers in metres, got {position!r}.")
    return vector, checked_rotation(rotation, "rotation")


def _checked_joints(model: mujoco.MjModel, q: npt.ArrayLike, field: str) -> np.ndarray:
    joints = np.asarray(q, dtype=float)
    if joints.shape != (model.nq,) or not np.all(np.isfinite(joints)):
        raise InputError(f"{field} must be {model.nq} joint angles in radians, got {q!r}.")
    outside = (joints < model.jnt_range[:, 0]) | (joints > model.jnt_range[:, 1])
    if np.any(outside):
        joint = int(np.argmax(outside))
        raise InputError(
            f"{field} puts {joint_names(model)[joint]} at {joints[joint]:.4f} rad, outside its range "
            f"{format_vector(model.jnt_range[joint])} rad."
        )
    return joints
