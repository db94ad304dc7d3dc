"""The IK's kinematic model of an arm (:func:`build_ik_model`) and what it tells of itself: its joints,
their speed limits, home, the robot's name, and the sentences that name a joint at its limit.

The model is the arm of a :class:`~sloshtray.sim.robot.description.RobotDescription` (its driven joints
only) plus a ``tool_site`` rigidly fixed to the flange; it never sees the glass's pendulum joints.
"""

from __future__ import annotations

from collections.abc import Sequence

import mujoco
import numpy as np
import numpy.typing as npt

from sloshtray.errors import InputError
from sloshtray.rotations import matrices_from_wxyz, wxyz_from_matrix
from sloshtray.sim.robot.description import (
    HOME_KEYFRAME,
    SPEED_LIMIT_NUMERIC,
    RobotDescription,
    load_robot,
)

TOOL_SITE = "tool_site"


def joint_speed_limits(model: mujoco.MjModel) -> np.ndarray:
    """The joint speed limits of an IK model (its custom numeric), (n,) [rad/s]."""
    return np.array(model.numeric(SPEED_LIMIT_NUMERIC).data, dtype=float)


def joint_names(model: mujoco.MjModel) -> list[str]:
    """The IK model's joints (the robot's driven joints), base to flange."""
    return [model.joint(j).name for j in range(model.njnt)]


def robot_label(model: mujoco.MjModel) -> str:
    """The robot's name in sentences (the IK model's name, see :func:`build_ik_model`)."""
    return model.names.split(b"\0", 1)[0].decode()


def home(ik_model: mujoco.MjModel) -> np.ndarray:
    """The robot's home configuration stored in the IK model, (n,) [rad]."""
    return ik_model.key(HOME_KEYFRAME).qpos.copy()


def build_ik_model(
    tool_position: npt.ArrayLike,
    tool_rotation: npt.ArrayLike,
    robot: RobotDescription | None = None,
) -> mujoco.MjModel:
    """The robot's arm with a site ``tool_site`` rigidly fixed to the flange, for IK only.

    The model keeps the driven joints only (base to flange), carries their speed limits as the custom
    numeric ``max_joint_speed`` and home as the keyframe ``home``, and is named after the robot's label.

    Args:
        tool_position: Tool-site origin in the flange frame (the robot's flange site), (3,) [m].
        tool_rotation: R_flange_tool, the tool-site axes in the flange frame (``rotations``), (3, 3).
        robot: The arm (default: the default robot).
    """
    robot = robot or load_robot()
    position = np.asarray(tool_position, dtype=float)
    rotation = checked_rotation(tool_rotation, "tool_rotation")
    if position.shape != (3,) or not np.all(np.isfinite(position)):
        raise InputError(
            f"tool_position must be 3 finite numbers in metres, got {tool_position!r}."
        )
    spec = _arm_spec(robot)
    flange = spec.site(robot.flange_site)
    flange_rotation = matrices_from_wxyz(flange.quat)
    spec.body(robot.flange_body).add_site(
        name=TOOL_SITE,
        pos=flange.pos + flange_rotation @ position,
        quat=wxyz_from_matrix(flange_rotation @ rotation),
    )
    return spec.compile()


def _arm_spec(robot: RobotDescription) -> mujoco.MjSpec:
    """The robot MJCF with only its driven joints, their speed limits and home, named as the robot."""
    spec = mujoco.MjSpec.from_file(str(robot.mjcf_path))
    spec.modelname = robot.label
    for key in list(spec.keys):
        spec.delete(key)
    for joint in list(spec.joints):
        if joint.name not in robot.joints:
            spec.delete(joint)
    for numeric in list(spec.numerics):
        if numeric.name == SPEED_LIMIT_NUMERIC:
            spec.delete(numeric)
    spec.add_numeric(name=SPEED_LIMIT_NUMERIC, data=robot.max_speed.tolist())
    spec.add_key(name=HOME_KEYFRAME, qpos=robot.home.tolist())
    return spec


def checked_rotation(rotation: npt.ArrayLike, field: str) -> np.ndarray:
    """``rotation`` as a 3x3 rotation matrix; InputError naming ``field`` otherwise."""
    matrix = np.asarray(rotation, dtype=float)
    if (
        matrix.shape != (3, 3)
        or not np.allclose(matrix.T @ matrix, np.eye(3), atol=1e-6)
        or np.linalg.det(matrix) < 0.0
    ):
        raise InputError(f"{field} must be a 3x3 rotation matrix, got {np.array2string(matrix)}.")
    return matrix


def limit_note(ik_model: mujoco.MjModel, q: np.ndarray) -> str:
    """', with JOINT at its position limit' for the joint closest to a limit (within 1e-3 rad)."""
    lower, upper = ik_model.jnt_range[:, 0], ik_model.jnt_range[:, 1]
    margin = np.minimum(q - lower, upper - q)
    joint = int(np.argmin(margin))
    if margin[joint] > 1e-3:
        return ""
    return f", with {joint_names(ik_model)[joint]} at its position limit ({q[joint]:.3f} rad)"


def format_vector(values: Sequence[float] | np.ndarray) -> str:
    """Numbers as '(a, b, c)' with three decimals, for the sentences of a refusal."""
    return "(" + ", ".join(f"{value:.3f}" for value in np.asarray(values)) + ")"
