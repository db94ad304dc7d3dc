"""Forward kinematics of bodies, sites and geoms over many joint rows at once: the one helper for
every caller that poses a trajectory (the IK's tool checks, the contact check, the recording's bodies).

MuJoCo's ``mj_kinematics`` poses one configuration per call; a trajectory check at every physics step
(thousands of rows) spends most of its time in the Python loop around it. Here each body on the paths
from the world to the frames is posed for all rows together, as ``mj_kinematics`` does it: the body's
frame at ``body_pos``/``body_quat`` in its parent's, then each of its joints in turn, a hinge's
rotation by qpos − qpos0 about ``jnt_axis`` through ``jnt_pos``, a slide's shift by qpos − qpos0
along it. Models with a ball or free joint or a mocap body on a path loop over ``mj_kinematics``
instead. Either way, a run of rows that agree on the joints of those paths is posed once.
"""

from __future__ import annotations

from collections.abc import Sequence

import mujoco
import numpy as np

_OBJ = mujoco.mjtObj
_MOVING = (int(mujoco.mjtJoint.mjJNT_HINGE), int(mujoco.mjtJoint.mjJNT_SLIDE))
_IDENTITY_QUATERNION = np.array([1.0, 0.0, 0.0, 0.0])


def frame_poses(
    model: mujoco.MjModel, kind: mujoco.mjtObj, ids: Sequence[int], q: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """World positions (T, F, 3) and rotations (T, F, 3, 3) of the frames ``ids`` of ``kind``
    (``mjOBJ_BODY``, ``mjOBJ_SITE`` or ``mjOBJ_GEOM``) at joint rows q (T, nq), as ``mj_kinematics``
    gives them (``xpos``/``xmat``, ``site_xpos``/``site_xmat``, ``geom_xpos``/``geom_xmat``)."""
    ids = np.asarray(ids, dtype=int)
    bodies = _frame_bodies(model, kind, ids)
    path = _bodies_on_paths(model, bodies)
    addresses = np.unique(
        [
            model.jnt_qposadr[j]
            for b in path
            for j in range(model.body_jntadr[b], model.body_jntadr[b] + model.body_jntnum[b])
        ]
    ).astype(int)
    changed = np.ones(q.shape[0], dtype=bool)
    changed[1:] = np.any(q[1:, addresses] != q[:-1, addresses], axis=1)
    distinct = q[changed]
    if _vectorisable(model, path):
        positions, rotations = _chain_poses(model, kind, ids, bodies, path, distinct)
    else:
        positions, rotations = _looped_poses(model, kind, ids, distinct)
    if changed.all():
        return positions, rotations
    rows = np.cumsum(changed) - 1  # each row's distinct row
    return positions[rows], rotations[rows]


def site_poses(model: mujoco.MjModel, site: int, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """World positions (T, 3) and rotations (T, 3, 3) of one site at joint rows q (T, nq)."""
    positions, rotations = frame_poses(model, _OBJ.mjOBJ_SITE, [site], q)
    return positions[:, 0], rotations[:, 0]


def _frame_bodies(model: mujoco.MjModel, kind: mujoco.mjtObj, ids: np.ndarray) -> np.ndarray:
    if kind == _OBJ.mjOBJ_BODY:
        return ids
    if kind == _OBJ.mjOBJ_SITE:
        return model.site_bodyid[ids]
    if kind == _OBJ.mjOBJ_GEOM:
        return model.geom_bodyid[ids]
    raise ValueError(f"frame_poses poses bodies, sites and geoms, not {kind!r}.")


def _frame_offsets(
    model: mujoco.MjModel, kind: mujoco.mjtObj, ids: np.ndarray
) -> tuple[np.ndarray, np.ndarray] | None:
    """The frames' positions (F, 3) and quaternions (F, 4) in their bodies; None for bodies."""
    if kind == _OBJ.mjOBJ_SITE:
        return model.site_pos[ids], model.site_quat[ids]
    if kind == _OBJ.mjOBJ_GEOM:
        return model.geom_pos[ids], model.geom_quat[ids]
    return None


def _bodies_on_paths(model: mujoco.MjModel, bodies: np.ndarray) -> list[int]:
    """Every body (but the world) from the world down to ``bodies``, parents before children."""
    path: set[int] = set()
    for body in bodies.tolist():
        while body > 0 and body not in path:
            path.add(body)
            body = int(model.body_parentid[body])
    return sorted(path)  # MuJoCo numbers every parent before its children


def _vectorisable(model: mujoco.MjModel, path: list[int]) -> bool:
    """True when every joint on the path is a hinge or a slide and no body is a mocap body."""
    for body in path:
        if model.body_mocapid[body] >= 0:
            return False
        first, count = int(model.body_jntadr[body]), int(model.body_jntnum[body])
        if any(int(model.jnt_type[j]) not in _MOVING for j in range(first, first + count)):
            return False
    return True


def _chain_poses(
    model: mujoco.MjModel,
    kind: mujoco.mjtObj,
    ids: np.ndarray,
    bodies: np.ndarray,
    path: list[int],
    q: np.ndarray,
) -> tuple[np.ndarray, np.ndarray]:
    """The frames at rows q, every body on ``path`` posed for all rows at once (module docstring)."""
    rows = q.shape[0]
    poses = {0: (np.zeros((rows, 3)), np.tile(np.eye(3), (rows, 1, 1)))}  # the world
    for body in path:
        position, rotation = poses[int(model.body_parentid[body])]
        if model.body_pos[body].any():
            position = position + _turn(rotation, model.body_pos[body])
        if not np.array_equal(model.body_quat[body], _IDENTITY_QUATERNION):
            rotation = _compose(rotation, _quaternion_matrix(model.body_quat[body]))
        first = int(model.body_jntadr[body])
        for joint in range(first, first + int(model.body_jntnum[body])):
            address = model.jnt_qposadr[joint]
            amount = q[:, address] - model.qpos0[address]
            unit = model.jnt_axis[joint] / np.linalg.norm(model.jnt_axis[joint])
            if int(model.jnt_type[joint]) == int(mujoco.mjtJoint.mjJNT_SLIDE):
                position = position + amount[:, None] * _turn(rotation, unit)
                continue
            turned = _turned(rotation, unit, amount)
            anchor = model.jnt_pos[joint]
            if anchor.any():  # the hinge's axis runs through the anchor, not the body's origin
                position = position + _turn(rotation, anchor) - _turn(turned, anchor)
            rotation = turned
        poses[body] = position, rotation
    offsets = _frame_offsets(model, kind, ids)
    positions = np.empty((rows, ids.size, 3))
    rotations = np.empty((rows, ids.size, 3, 3))
    for column, body in enumerate(bodies.tolist()):
        position, rotation = poses[body]
        if offsets is None:
            positions[:, column], rotations[:, column] = position, rotation
            continue
        offset, quaternion = offsets[0][column], offsets[1][column]
        positions[:, column] = position + _turn(rotation, offset)
        rotations[:, column] = _compose(rotation, _quaternion_matrix(quaternion))
    return positions, rotations


def _turned(rotations: np.ndarray, unit: np.ndarray, angles: np.ndarray) -> np.ndarray:
    """Rows R (T, 3, 3) turned about the unit axis (3,) of their frame by angles (T,): R·Rot(axis, θ).

    About a frame axis e_i two columns mix (a, b the next axes in cyclic order):
    c_a' = cos θ c_a + sin θ c_b, c_b' = cos θ c_b − sin θ c_a. About any other axis, Rodrigues:
    R + sin θ·(R K) + (1 − cos θ)·(R K²), K the axis' cross matrix (two constant products)."""
    nonzero = np.flatnonzero(unit)
    if nonzero.size == 1:
        axis = int(nonzero[0])
        a, b = (axis + 1) % 3, (axis + 2) % 3
        sine, cosine = np.sin(unit[axis] * angles)[:, None], np.cos(angles)[:, None]
        turned = rotations.copy()
        turned[:, :, a] = cosine * rotations[:, :, a] + sine * rotations[:, :, b]
        turned[:, :, b] = cosine * rotations[:, :, b] - sine * rotations[:, :, a]
        return turned
    rows = rotations.shape[0]
    cross = np.array([[0.0, -unit[2], unit[1]], [unit[2], 0.0, -unit[0]], [-unit[1], unit[0], 0.0]])
    sine, versine = np.sin(angles)[:, None], (1.0 - np.cos(angles))[:, None]
    return (
        rotations.reshape(rows, 9)
        + sine * _compose(rotations, cross).reshape(rows, 9)
        + versine * _compose(rotations, cross @ cross).reshape(rows, 9)
    ).reshape(rows, 3, 3)


def _looped_poses(
    model: mujoco.MjModel, kind: mujoco.mjtObj, ids: np.ndarray, q: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """The frames at rows q by one ``mj_kinematics`` per row."""
    data = mujoco.MjData(model)
    state = data.qpos  # views, bound once (each attribute access builds a new array)
    xpos, xmat = {
        _OBJ.mjOBJ_BODY: (data.xpos, data.xmat),
        _OBJ.mjOBJ_SITE: (data.site_xpos, data.site_xmat),
        _OBJ.mjOBJ_GEOM: (data.geom_xpos, data.geom_xmat),
    }[kind]
    positions = np.empty((q.shape[0], ids.size, 3))
    rotations = np.empty((q.shape[0], ids.size, 9))
    for k, row in enumerate(q):
        state[:] = row
        mujoco.mj_kinematics(model, data)
        positions[k], rotations[k] = xpos[ids], xmat[ids]
    return positions, rotations.reshape(q.shape[0], ids.size, 3, 3)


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


def _quaternion_matrix(quaternion: np.ndarray) -> np.ndarray:
    """The rotation matrix of a unit quaternion (w, x, y, z)."""
    matrix = np.zeros(9)
    mujoco.mju_quat2Mat(matrix, np.asarray(quaternion, dtype=float))
    return matrix.reshape(3, 3)
