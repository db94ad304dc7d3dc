"""Joint trajectories of a robot arm that move a rigid tool along a pose trajectory (mink differential IK).

The IK works on its own kinematic model, :func:`build_ik_model`: the arm of a
:class:`~sloshtray.sim.robot.description.RobotDescription` (its driven joints only) plus a ``tool_site``
rigidly fixed to the flange. It never sees the glass's pendulum joints. Each trajectory sample is solved
by a few IK iterations from the previous sample's joints, with these limits and tasks:

- mink's ``ConfigurationLimit``: the joint position ranges of the MJCF;
- :class:`SampleVelocityLimit`, a mink ``VelocityLimit`` at the arm's speed limits that bounds the total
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

from collections.abc import Sequence
from dataclasses import dataclass

import mink
import mujoco
import numpy as np
import numpy.typing as npt

from sloshtray.errors import InputError
from sloshtray.rotations import (
    matrices_from_wxyz,
    rotation_angle,
    rotation_angles,
    wxyz_from_matrix,
)
from sloshtray.sim.robot.chain_kinematics import site_poses
from sloshtray.sim.robot.description import (
    HOME_KEYFRAME,
    SPEED_LIMIT_NUMERIC,
    RobotDescription,
    load_robot,
)

TOOL_SITE = "tool_site"
SOLVER = "daqp"
# Pseudo-time step of the static solve: each iteration moves a joint by at most v_max * 0.05 s.
_START_STEP = 0.05
_START_MAX_ITERATIONS = 500
# Cost of the posture task of a redundant arm, against 1 for the tool pose: it only acts in the null space
# in practice (the tool errors it causes stay far below the tracking tolerances).
POSTURE_COST = 1e-3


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


class SampleVelocityLimit(mink.VelocityLimit):
    """mink ``VelocityLimit`` that bounds the displacement from an anchor, not one solve step.

    Set ``anchor`` to the previous sample's joints; every IK iteration of the sample then keeps
    |q + Δq − anchor| ≤ v_max·dt, so the sample as a whole respects the speed limit.
    """

    def __init__(self, model: mujoco.MjModel, max_speed: npt.ArrayLike) -> None:
        super().__init__(
            model, dict(zip(joint_names(model), np.asarray(max_speed, float), strict=True))
        )
        self.anchor = np.zeros(model.nq)

    def compute_qp_inequalities(
        self, configuration: mink.Configuration, dt: float
    ) -> mink.Constraint:
        """G Δq ≤ h with the bounds of the step window [anchor − v_max dt, anchor + v_max dt]."""
        assert self.projection_matrix is not None
        offset = (configuration.q - self.anchor)[self.indices]
        window = dt * self.limit
        return mink.Constraint(
            G=np.vstack([self.projection_matrix, -self.projection_matrix]),
            h=np.hstack([window - offset, window + offset]),
        )


def joint_speed_limits(model: mujoco.MjModel) -> np.ndarray:
    """The joint speed limits of an IK model (its custom numeric), (n,) [rad/s]."""
    return np.array(model.numeric(SPEED_LIMIT_NUMERIC).data, dtype=float)


def joint_names(model: mujoco.MjModel) -> list[str]:
    """The IK model's joints (the robot's driven joints), base to flange."""
    return [model.joint(j).name for j in range(model.njnt)]


def robot_label(model: mujoco.MjModel) -> str:
    """The robot's name in sentences (the IK model's name, see :func:`build_ik_model`)."""
    return model.names.split(b"\0", 1)[0].decode()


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
    rotation = _checked_rotation(tool_rotation, "tool_rotation")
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
        f"The tool pose at position {_format_vector(target_position)} m is out of the {robot_label(ik_model)}'s reach "
        f"on the arm configuration of the seed {_format_vector(seed)} rad (stopped at "
        f"{_format_vector(configuration.q)} rad{_limit_note(ik_model, configuration.q)}, "
        f"remaining error {position_error:.3g} m, {orientation_error:.3g} rad)."
    )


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
        ik_model: Model from :func:`build_ik_model`.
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
            f"The tool target at t = {k * dt:.3f} s, position {_format_vector(target_position)} m, "
            f"is out of the {robot_label(ik_model)}'s reach{_limit_note(ik_model, q[k])}."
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
    note = _limit_note(ik_model, q[k])
    return f"The tool target at t = {k * dt:.3f} s cannot be followed{note or ' from the previous pose'}."


def _limit_note(ik_model: mujoco.MjModel, q: np.ndarray) -> str:
    """', with JOINT at its position limit' for the joint closest to a limit (within 1e-3 rad)."""
    lower, upper = ik_model.jnt_range[:, 0], ik_model.jnt_range[:, 1]
    margin = np.minimum(q - lower, upper - q)
    joint = int(np.argmin(margin))
    if margin[joint] > 1e-3:
        return ""
    return f", with {joint_names(ik_model)[joint]} at its position limit ({q[joint]:.3f} rad)"


def tool_task(position: np.ndarray, rotation: np.ndarray) -> mink.FrameTask:
    task = mink.FrameTask(
        TOOL_SITE, "site", position_cost=1.0, orientation_cost=1.0, lm_damping=1.0
    )
    task.set_target(se3(position, rotation))
    return task


def home(ik_model: mujoco.MjModel) -> np.ndarray:
    """The robot's home configuration stored in the IK model, (n,) [rad]."""
    return ik_model.key(HOME_KEYFRAME).qpos.copy()


def tool_tasks(
    ik_model: mujoco.MjModel, position: np.ndarray, rotation: np.ndarray, posture: np.ndarray
) -> list[mink.Task]:
    """The tool pose task (first), and for a redundant arm a posture task holding ``posture`` (the
    start configuration: a target elsewhere would drive the self-motion at the speed limits)."""
    task = tool_task(position, rotation)
    if ik_model.nv <= 6:
        return [task]
    hold = mink.PostureTask(ik_model, cost=POSTURE_COST)
    hold.set_target(posture)
    return [task, hold]


def se3(position: np.ndarray, rotation: np.ndarray) -> mink.SE3:
    return mink.SE3.from_rotation_and_translation(mink.SO3.from_matrix(rotation), position)


def _tool_errors(
    configuration: mink.Configuration, position: np.ndarray, rotation: np.ndarray
) -> tuple[float, float]:
    site = configuration.model.site(TOOL_SITE).id
    achieved = configuration.data.site_xmat[site].reshape(3, 3)
    position_error = float(np.linalg.norm(configuration.data.site_xpos[site] - position))
    return position_error, rotation_angle(rotation, achieved)


def _checked_rotation(rotation: npt.ArrayLike, field: str) -> np.ndarray:
    matrix = np.asarray(rotation, dtype=float)
    if (
        matrix.shape != (3, 3)
        or not np.allclose(matrix.T @ matrix, np.eye(3), atol=1e-6)
        or np.linalg.det(matrix) < 0.0
    ):
        raise InputError(f"{field} must be a 3x3 rotation matrix, got {np.array2string(matrix)}.")
    return matrix


def _checked_pose(
    position: npt.ArrayLike, rotation: npt.ArrayLike
) -> tuple[np.ndarray, np.ndarray]:
    vector = np.asarray(position, dtype=float)
    if vector.shape != (3,) or not np.all(np.isfinite(vector)):
        raise InputError(f"position must be 3 finite numbers in metres, got {position!r}.")
    return vector, _checked_rotation(rotation, "rotation")


def _checked_joints(model: mujoco.MjModel, q: npt.ArrayLike, field: str) -> np.ndarray:
    joints = np.asarray(q, dtype=float)
    if joints.shape != (model.nq,) or not np.all(np.isfinite(joints)):
        raise InputError(f"{field} must be {model.nq} joint angles in radians, got {q!r}.")
    outside = (joints < model.jnt_range[:, 0]) | (joints > model.jnt_range[:, 1])
    if np.any(outside):
        joint = int(np.argmax(outside))
        raise InputError(
            f"{field} puts {joint_names(model)[joint]} at {joints[joint]:.4f} rad, outside its range "
            f"{_format_vector(model.jnt_range[joint])} rad."
        )
    return joints


def _format_vector(values: Sequence[float] | np.ndarray) -> str:
    return "(" + ", ".join(f"{value:.3f}" for value in np.asarray(values)) + ")"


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
    """Tool-site positions (T, 3) [m] and rotations (T, 3, 3) at joint rows q (T, nq).

    Each run of equal rows (the holds of a trajectory) is posed once: its distinct rows all at once
    for an arm of hinges (:mod:`chain_kinematics`), else one ``mj_kinematics`` per distinct row.
    """
    site = ik_model.site(TOOL_SITE).id
    changed = np.ones(q.shape[0], dtype=bool)
    changed[1:] = np.any(q[1:] != q[:-1], axis=1)
    distinct = q[changed]
    poses = site_poses(ik_model, site, distinct)
    if poses is None:
        data = mujoco.MjData(ik_model)
        positions, rotations = np.empty((distinct.shape[0], 3)), np.empty((distinct.shape[0], 9))
        for k, row in enumerate(distinct):
            data.qpos[:] = row
            mujoco.mj_kinematics(ik_model, data)
            positions[k], rotations[k] = data.site_xpos[site], data.site_xmat[site]
        poses = positions, rotations.reshape(-1, 3, 3)
    rows = np.cumsum(changed) - 1  # each row's distinct row
    return poses[0][rows], poses[1][rows]
