"""Rotations with their frames in the names, on scipy's ``Rotation`` (one home for every part).

Convention: ``R_a_b`` is the orientation of frame b in frame a: its columns are b's axes in a's
coordinates, so it maps a vector's b coordinates to its a coordinates (v_a = R_a_b v_b) and
R_a_c = R_a_b R_b_c. MuJoCo writes quaternions scalar first (w, x, y, z); scipy, rerun and the
measured trajectory files scalar last (x, y, z, w): the functions below name the order they take.
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt
from scipy.spatial.transform import Rotation

# The glass mount: the container frame in the flange frame is Rx(π), a half turn about the flange's
# x axis. Container x = flange x, container y = −flange y, container z = −flange z: with the flange
# pointing down the glass axis points up. A half turn is its own inverse (R_flange_container =
# R_container_flange), which is why the direction was easy to get wrong; the name states it.
R_FLANGE_CONTAINER = np.diag([1.0, -1.0, -1.0])
QUAT_WXYZ_FLANGE_CONTAINER = (0.0, 1.0, 0.0, 0.0)  # the same half turn, MuJoCo's order

E_Z = np.array([0.0, 0.0, 1.0])


def matrices_from_wxyz(quaternions_wxyz: npt.ArrayLike) -> np.ndarray:
    """Rotation matrices (..., 3, 3) of unit quaternions (..., 4) in MuJoCo's (w, x, y, z) order."""
    return Rotation.from_quat(
        np.asarray(quaternions_wxyz, dtype=float), scalar_first=True
    ).as_matrix()


def wxyz_from_matrix(rotation: npt.ArrayLike) -> np.ndarray:
    """Unit quaternions (..., 4) in MuJoCo's (w, x, y, z) order of rotation matrices (..., 3, 3), w ≥ 0."""
    quaternion = Rotation.from_matrix(np.asarray(rotation, dtype=float)[..., :3, :3]).as_quat(
        canonical=True, scalar_first=True
    )
    return quaternion


def rotation_angles(rotations_a: npt.ArrayLike, rotations_b: npt.ArrayLike) -> np.ndarray:
    """Angles [rad] of the rotations R_aᵀ R_b between orientations (..., 3, 3), accurate near zero.

    θ = atan2(sin θ, cos θ) with 2 cos θ = tr(R_aᵀ R_b) − 1 and 2 sin θ = |Σ_k a_k × b_k| (the columns
    a_k, b_k: the relative rotation's antisymmetric part, turned into a's frame): accurate at every
    angle, and without a matrix factorisation per row.
    """
    a, b = np.asarray(rotations_a, dtype=float), np.asarray(rotations_b, dtype=float)
    ax, ay, az = a[..., 0, :], a[..., 1, :], a[..., 2, :]  # the columns' x, y, z: (..., 3) over k
    bx, by, bz = b[..., 0, :], b[..., 1, :], b[..., 2, :]
    cross_x = (ay * bz - az * by).sum(axis=-1)
    cross_y = (az * bx - ax * bz).sum(axis=-1)
    cross_z = (ax * by - ay * bx).sum(axis=-1)
    sine = 0.5 * np.sqrt(cross_x**2 + cross_y**2 + cross_z**2)
    cosine = 0.5 * ((a * b).sum(axis=(-2, -1)) - 1.0)
    return np.arctan2(sine, cosine)


def rotations_about(axis: npt.ArrayLike, angles: npt.ArrayLike) -> np.ndarray:
    """Rotations (T, 3, 3) by ``angles`` (T,) [rad] about one unit ``axis`` (3,), right-handed."""
    rotvecs = np.outer(np.asarray(angles, dtype=float), np.asarray(axis, dtype=float))
    return Rotation.from_rotvec(rotvecs).as_matrix()


def tilt_rotvecs(axes_world: npt.ArrayLike) -> np.ndarray:
    """Rotation vectors (T, 3) of the tilts: the smallest rotation taking e_z to each unit axis (T, 3).

    It turns about e_z × a by the angle between e_z and a (no twist about the axis); zero for a = e_z.
    """
    axes = np.asarray(axes_world, dtype=float)
    cross = np.cross(E_Z, axes)
    sine = np.linalg.norm(cross, axis=-1)
    angle = np.arctan2(sine, axes[..., 2])
    direction = np.divide(
        cross, sine[..., None], out=np.zeros_like(cross), where=sine[..., None] > 0
    )
    return direction * angle[..., None]


def tilt_rotations_world_container(axes_world: npt.ArrayLike) -> np.ndarray:
    """The tilt frames R_t (T, 3, 3) in the world of glass axes a (T, 3): see :func:`tilt_rotvecs`."""
    return Rotation.from_rotvec(tilt_rotvecs(axes_world)).as_matrix()


def rotation_angle(rotation_a: npt.ArrayLike, rotation_b: npt.ArrayLike) -> float:
    """Angle [rad] of the rotation R_aᵀ R_b between two orientations (3, 3), accurate near zero."""
    return float(rotation_angles(rotation_a, rotation_b))
