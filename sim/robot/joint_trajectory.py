"""A joint trajectory of the arm with the tool poses it achieves (forward kinematics of the IK model)
and their errors against the targets: the result of every tracker, and of a trajectory read back."""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np
import numpy.typing as npt

from sloshtray.errors import InputError
from sloshtray.rotations import rotation_angles
from sloshtray.sim.robot.chain_kinematics import site_poses
from sloshtray.sim.robot.ik_model import TOOL_SITE, joint_speed_limits


@dataclass(frozen=True)
class JointTrajectory:
    """Joint trajectory of the arm and the tool poses it achieves, one row per sample.

    Attributes:
        t: Sample times, (T,) [s], starting at 0.
        q: Joint angles, (T, n) [rad], in the order of the robot's driven joints.
        qd: Joint speeds, (T, n) [rad/s] (central differences of q; one-sided at the ends).
        tool_positions: Achieved tool-site positions in the world, (T, 3) [m].
        tool_rotations: Achieved tool-site orientations (tool-to-world), (T, 3, 3).
        max_position_error: Largest distance between achieved and target tool position [m].
        max_orientation_error: Largest rotation angle between achieved and target orientation [rad].
        peak_speed_ratio: Peak |qd| of each joint as a fraction of its speed limit, (n,).
    """

    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    tool_positions: np.ndarray
    tool_rotations: np.ndarray
    max_position_error: float
    max_orientation_error: float
    peak_speed_ratio: np.ndarray


def check_tool_targets(
    positions: npt.ArrayLike, rotations: npt.ArrayLike, dt: float
) -> tuple[np.ndarray, np.ndarray]:
    """Target positions (T, 3) and rotations (T, 3, 3) as arrays; InputError on bad shapes or dt."""
    target_positions = np.asarray(positions, dtype=float)
    target_rotations = np.asarray(rotations, dtype=float)
    count = target_positions.shape[0] if target_positions.ndim == 2 else 0
    if count < 2 or target_positions.shape != (count, 3):
        raise InputError(
            f"positions must have shape (T, 3) with T >= 2, got {target_positions.shape}."
        )
    if target_rotations.shape != (count, 3, 3):
        raise InputError(
            f"rotations must have shape ({count}, 3, 3), got {target_rotations.shape}."
        )
    if not dt > 0.0:
        raise InputError(f"dt must be positive, got {dt!r} s.")
    return target_positions, target_rotations


def joint_trajectory_from_samples(
    ik_model: mujoco.MjModel,
    t: npt.ArrayLike,
    q: npt.ArrayLike,
    qd: npt.ArrayLike,
    target_positions: np.ndarray,
    target_rotations: np.ndarray,
) -> JointTrajectory:
    """A given joint trajectory (e.g. a spline, or a file read back) with the tool poses it gives
    (forward kinematics of the IK model) and their errors against the targets."""
    t, q, qd = (np.asarray(a, dtype=float) for a in (t, q, qd))
    positions, rotations = tool_poses(ik_model, q)
    return JointTrajectory(
        t=t,
        q=q,
        qd=qd,
        tool_positions=positions,
        tool_rotations=rotations,
        max_position_error=float(np.linalg.norm(positions - target_positions, axis=1).max()),
        max_orientation_error=float(rotation_angles(target_rotations, rotations).max()),
        peak_speed_ratio=np.abs(qd).max(axis=0) / joint_speed_limits(ik_model),
    )


def tool_poses(ik_model: mujoco.MjModel, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Tool-site positions (T, 3) [m] and rotations (T, 3, 3) at joint rows q (T, nq)
    (:mod:`~sloshtray.sim.robot.chain_kinematics`: all rows at once, each run of equal rows once)."""
    return site_poses(ik_model, ik_model.site(TOOL_SITE).id, q)
