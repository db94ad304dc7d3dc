"""The rotations module against independent facts: MuJoCo's own quaternion routines, the matrix
exponential, and rotations whose angle and action are known by hand."""

from __future__ import annotations

import mujoco
import numpy as np
from scipy.linalg import expm

from sloshtray.rotations import (
    QUAT_WXYZ_FLANGE_CONTAINER,
    R_FLANGE_CONTAINER,
    matrices_from_wxyz,
    rotation_angle,
    rotation_angles,
    rotations_about,
    tilt_rotations_world_container,
    tilt_rotvecs,
    wxyz_from_matrix,
)

RNG = np.random.default_rng(11)
E_X, E_Y, E_Z = np.eye(3)


def _mujoco_matrix(quaternion_wxyz: np.ndarray) -> np.ndarray:
    matrix = np.zeros(9)
    mujoco.mju_quat2Mat(matrix, np.asarray(quaternion_wxyz, dtype=float))
    return matrix.reshape(3, 3)


def _skew(v: np.ndarray) -> np.ndarray:
    return np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])


def test_the_flange_mount_turns_the_glass_upright_under_a_downward_flange() -> None:
    # Container z (the glass axis) is −flange z, container x is flange x: a half turn about x.
    np.testing.assert_array_equal(R_FLANGE_CONTAINER @ E_Z, -E_Z)
    np.testing.assert_array_equal(R_FLANGE_CONTAINER @ E_X, E_X)
    np.testing.assert_array_equal(R_FLANGE_CONTAINER @ E_Y, -E_Y)
    np.testing.assert_allclose(R_FLANGE_CONTAINER, expm(np.pi * _skew(E_X)), atol=1e-15)
    # A flange pointing down (flange z = −world z, x kept) holds the glass axis up in the world.
    R_world_flange = np.diag([1.0, -1.0, -1.0])
    np.testing.assert_array_equal((R_world_flange @ R_FLANGE_CONTAINER) @ E_Z, E_Z)
    # The MuJoCo quaternion of the mount is the same rotation, read by MuJoCo itself.
    np.testing.assert_array_equal(
        _mujoco_matrix(np.array(QUAT_WXYZ_FLANGE_CONTAINER)), R_FLANGE_CONTAINER
    )


def test_quaternions_are_read_in_mujocos_scalar_first_order() -> None:
    quaternions = RNG.normal(size=(20, 4))
    quaternions /= np.linalg.norm(quaternions, axis=1, keepdims=True)
    matrices = matrices_from_wxyz(quaternions)
    for quaternion, matrix in zip(quaternions, matrices, strict=True):
        np.testing.assert_allclose(matrix, _mujoco_matrix(quaternion), atol=1e-14)
        back = wxyz_from_matrix(matrix)
        assert back[0] >= 0.0
        np.testing.assert_allclose(back, np.sign(quaternion[0]) * quaternion, atol=1e-12)
    # (w, x, y, z) = (cos 45°, 0, 0, sin 45°) is a quarter turn about z: x goes to y.
    quarter = np.array([np.cos(np.pi / 4), 0.0, 0.0, np.sin(np.pi / 4)])
    np.testing.assert_allclose(matrices_from_wxyz(quarter) @ E_X, E_Y, atol=1e-15)


def test_rotation_angles_of_composed_rotations() -> None:
    a, b = 0.3, 0.45
    Rz_a, Rz_b = rotations_about(E_Z, [a, b])
    assert abs(rotation_angle(np.eye(3), Rz_a @ Rz_b) - (a + b)) < 1e-15
    assert abs(rotation_angle(Rz_a, Rz_b) - (b - a)) < 1e-15
    # Rx(90°) Ry(90°) is a third of a turn about (1, 1, 1)/√3.
    composed = rotations_about(E_X, [np.pi / 2])[0] @ rotations_about(E_Y, [np.pi / 2])[0]
    assert abs(rotation_angle(np.eye(3), composed) - 2 * np.pi / 3) < 1e-15
    np.testing.assert_allclose(composed @ np.ones(3), np.ones(3), atol=1e-15)
    # Accurate near zero, where arccos((trace − 1)/2) resolves only ~1e-8 rad.
    tiny = rotations_about(E_Y, [1e-10, 3e-9])
    np.testing.assert_allclose(rotation_angles(np.eye(3), tiny), [1e-10, 3e-9], rtol=1e-6)


def test_rotation_angles_at_any_angle_and_orientation() -> None:
    """Rotations by known angles about random axes, applied to random orientations: the angle
    between them comes back at every angle, a half turn and one just short of it included."""
    angles = np.concatenate([RNG.uniform(0.0, np.pi, 200), [np.pi, np.pi - 1e-7, 1e-7]])
    axes = RNG.normal(size=(angles.size, 3))
    axes /= np.linalg.norm(axes, axis=1, keepdims=True)
    turns = np.array([expm(_skew(angle * axis)) for angle, axis in zip(angles, axes, strict=True)])
    orientations = np.array([expm(_skew(v)) for v in RNG.normal(size=(angles.size, 3))])
    measured = rotation_angles(orientations, orientations @ turns)
    np.testing.assert_allclose(measured, angles, rtol=1e-9, atol=1e-14)


def test_rotations_about_an_axis_are_the_exponential_of_its_skew_matrix() -> None:
    axis = RNG.normal(size=3)
    axis /= np.linalg.norm(axis)
    angles = np.linspace(-3.0, 3.0, 7)
    for angle, matrix in zip(angles, rotations_about(axis, angles), strict=True):
        np.testing.assert_allclose(matrix, expm(angle * _skew(axis)), atol=1e-14)


def test_the_tilt_takes_e_z_to_the_axis_without_twist() -> None:
    axes = RNG.normal(size=(10, 3))
    axes[:, 2] = np.abs(axes[:, 2])
    axes /= np.linalg.norm(axes, axis=1, keepdims=True)
    axes[0] = E_Z
    tilts = tilt_rotations_world_container(axes)
    np.testing.assert_allclose(tilts @ E_Z, axes, atol=1e-14)
    rotvecs = tilt_rotvecs(axes)
    np.testing.assert_array_equal(rotvecs[:, 2], 0.0)  # about a horizontal axis: no yaw
    np.testing.assert_allclose(np.linalg.norm(rotvecs, axis=1), np.arccos(axes[:, 2]), atol=1e-7)
    np.testing.assert_array_equal(tilts[0], np.eye(3))
