"""Forward kinematics of a site over many joint rows at once, in numpy, for arms of hinge joints.

MuJoCo's ``mj_kinematics`` poses one configuration per call; a trajectory check at every physics step
(thousands of rows) spends most of its time in the Python loop around it. Here each body on the path
from the world to the site is posed for all rows together, as ``mj_kinematics`` does it: the body's
frame at ``body_pos``/``body_quat`` in its parent's, then its hinge's rotation by qpos − qpos0 about
``jnt_axis`` through ``jnt_pos``. Models with any other joint on the path return None (callers then
loop over ``mj_kinematics``).
"""

from __future__ import annotations

import mujoco
import numpy as np


def site_poses(
    model: mujoco.MjModel, site: int, q: np.ndarray
) -> tuple[np.ndarray, np.ndarray] | None:
    """World positions (T, 3) and rotations (T, 3, 3) of ``site`` at joint rows q (T, nq); None
    unless every joint on the path from the world to the site is a hinge of that body."""
    path = _body_path(model, int(model.site_bodyid[site]))
    if path is None:
        return None
    rows = q.shape[0]
    rotation = np.tile(np.eye(3), (rows, 1, 1))
    position = np.zeros((rows, 3))
    for body in path:
        position = position + _turn(rotation, model.body_pos[body])
        rotation = _compose(rotation, _quaternion_matrix(model.body_quat[body]))
        if model.body_jntnum[body]:
            joint = int(model.body_jntadr[body])
            angle = q[:, model.jnt_qposadr[joint]] - model.qpos0[model.jnt_qposadr[joint]]
            anchor = model.jnt_pos[joint]
            # R·Rot(axis, θ) = R + sin θ·(R K) + (1 − cos θ)·(R K²) (Rodrigues, K the axis' cross
            # matrix): two constant products for all rows, then scalars per row.
            unit = model.jnt_axis[joint] / np.linalg.norm(model.jnt_axis[joint])
            cross = np.array(
                [[0.0, -unit[2], unit[1]], [unit[2], 0.0, -unit[0]], [-unit[1], unit[0], 0.0]]
            )
            sine, versine = np.sin(angle)[:, None], (1.0 - np.cos(angle))[:, None]
            turned = (
                rotation.reshape(rows, 9)
                + sine * _compose(rotation, cross).reshape(rows, 9)
                + versine * _compose(rotation, cross @ cross).reshape(rows, 9)
            ).reshape(rows, 3, 3)
            position = position + _turn(rotation, anchor) - _turn(turned, anchor)
            rotation = turned
    site_position = position + _turn(rotation, model.site_pos[site])
    return site_position, _compose(rotation, _quaternion_matrix(model.site_quat[site]))


def _compose(rotations: np.ndarray, right: np.ndarray) -> np.ndarray:
    """Rows (T, 3, 3) times one matrix (3, 3): a single matrix product."""
    return (rotations.reshape(-1, 3) @ right).reshape(rotations.shape)


def _turn(rotations: np.ndarray, vector: np.ndarray) -> np.ndarray:
    """Rows (T, 3, 3) applied to one vector (3,): (T, 3)."""
    return (
        rotations[:, :, 0] * vector[0]
        + rotations[:, :, 1] * vector[1]
        + rotations[:, :, 2] * vector[2]
    )


def _body_path(model: mujoco.MjModel, body: int) -> list[int] | None:
    """Bodies from the world's first child down to ``body``; None if one has a joint but a hinge."""
    path = []
    while body > 0:
        count = int(model.body_jntnum[body])
        if count > 1 or (
            count == 1 and model.jnt_type[model.body_jntadr[body]] != mujoco.mjtJoint.mjJNT_HINGE
        ):
            return None
        path.append(body)
        body = int(model.body_parentid[body])
    return path[::-1]


def _quaternion_matrix(quaternion: np.ndarray) -> np.ndarray:
    """The rotation matrix of a unit quaternion (w, x, y, z)."""
    matrix = np.zeros(9)
    mujoco.mju_quat2Mat(matrix, np.asarray(quaternion, dtype=float))
    return matrix.reshape(3, 3)
