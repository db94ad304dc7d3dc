"""The servo's model-based torque feed-forward: inverse dynamics of the scene along the reference.

The arm, its armature, the glass and the liquid's pendulums on the plan's predicted angles, at every
IK sample (:func:`inverse_dynamics`); the robot's own link-weight compensation subtracted
(:func:`payload_feedforward`), as a UR controller that knows its payload would send.
"""

from __future__ import annotations

import mujoco
import numpy as np

from sloshtray.control.task.spatial_plan import SpatialTrajectory
from sloshtray.control.trajectory import Trajectory
from sloshtray.sim.episode.resampling import resample
from sloshtray.sim.episode.scene import Scene
from sloshtray.sim.robot.joint_trajectory import JointTrajectory

_INVERSE_DYNAMICS_OFF = mujoco.mjtDisableBit.mjDSBL_CONSTRAINT | mujoco.mjtDisableBit.mjDSBL_SENSOR


def inverse_dynamics(
    scene: Scene, joints: JointTrajectory, trajectory: Trajectory | SpatialTrajectory
) -> tuple[np.ndarray, np.ndarray]:
    """Joint torques (T, n) [N m] the reference motion needs, and (T, n) the link-weight share of them.

    Inverse dynamics of the composed scene (arm with its armature, glass, liquid) along the IK
    samples, with the pendulums on the plan's predicted angles: the first array is the whole torque
    each joint delivers; the second is the part the robot's own link-weight compensation
    (actuatorgravcomp) supplies.
    """
    physics, part = scene.physics, scene.part
    m = physics.model.ptr
    data = mujoco.MjData(m)
    robot = physics.bind(scene.joints)
    hinges = physics.bind(part.hinges_y + part.hinges_x)
    robot_q, robot_v = np.asarray(robot.qposadr), np.asarray(robot.dofadr)
    hinge_q, hinge_v = np.asarray(hinges.qposadr), np.asarray(hinges.dofadr)
    dt = float(joints.t[1] - joints.t[0])
    qdd = np.gradient(joints.qd, dt, axis=0)
    hinge_angles, hinge_rates = planned_hinges(trajectory)
    angles = resample(trajectory.t, hinge_angles, joints.t)
    rates = resample(trajectory.t, hinge_rates, joints.t)
    angle_accelerations = np.gradient(rates, dt, axis=0)
    qpos = np.tile(data.qpos, (joints.t.size, 1))
    qvel = np.zeros((joints.t.size, m.nv))
    qacc = np.zeros((joints.t.size, m.nv))
    qpos[:, robot_q], qvel[:, robot_v], qacc[:, robot_v] = joints.q, joints.qd, qdd
    qpos[:, hinge_q], qvel[:, hinge_v] = angles, rates
    qacc[:, hinge_v] = angle_accelerations
    repeated = np.zeros(joints.t.size, dtype=bool)
    repeated[1:] = (
        np.all(qpos[1:] == qpos[:-1], axis=1)
        & np.all(qvel[1:] == qvel[:-1], axis=1)
        & np.all(qacc[1:] == qacc[:-1], axis=1)
    )
    # One mj_inverse per distinct sample, with constraints and sensors off (the scene has no
    # collision detection): the reference motion touches nothing (the contact check after the
    # rollout confirms it), so they add nothing to the torques.
    distinct = np.flatnonzero(~repeated)
    forces = np.empty((distinct.size, 2, m.nv))
    flags = m.opt.disableflags
    m.opt.disableflags = flags | _INVERSE_DYNAMICS_OFF
    # MjData's arrays as views, bound once (each attribute access builds a new array); the rows
    # taken as views by iteration (an index per row costs more than the copy).
    q_in, v_in, a_in = data.qpos, data.qvel, data.qacc
    inverse, gravcomp = data.qfrc_inverse, data.qfrc_gravcomp
    samples = zip(
        qpos[distinct], qvel[distinct], qacc[distinct], *forces.swapaxes(0, 1), strict=True
    )
    try:
        for q_row, v_row, a_row, inverse_out, gravcomp_out in samples:
            q_in[:], v_in[:], a_in[:] = q_row, v_row, a_row
            mujoco.mj_inverse(m, data)
            inverse_out[:], gravcomp_out[:] = inverse, gravcomp
    finally:
        m.opt.disableflags = flags
    # A repeated sample takes the last distinct sample's torques.
    rows = np.cumsum(~repeated) - 1
    robot_forces = forces[rows][:, :, robot_v]
    return robot_forces[:, 0], robot_forces[:, 1]


def planned_hinges(trajectory: Trajectory | SpatialTrajectory) -> tuple[np.ndarray, np.ndarray]:
    """The plan's pendulum angles and rates (T, 2N) on MuJoCo's hinges, about y then about x."""
    if isinstance(trajectory, SpatialTrajectory):
        about_y, about_x, rate_y, rate_x = trajectory.hinge_angles()
        return np.hstack([about_y, about_x]), np.hstack([rate_y, rate_x])
    lateral = np.zeros_like(trajectory.angles)
    return np.hstack([trajectory.angles, lateral]), np.hstack([trajectory.angle_rates, lateral])


def payload_feedforward(
    scene: Scene, joints: JointTrajectory, trajectory: Trajectory | SpatialTrajectory
) -> np.ndarray:
    """Servo torques (T, n) [N m] that the reference motion needs beyond the servo's own terms.

    The :func:`inverse_dynamics` torques minus the link weights that the robot already compensates
    (actuatorgravcomp): like a UR controller that knows its payload. Sent as a position offset τ/kp
    on top of the velocity feed-forward.
    """
    torques, link_weights = inverse_dynamics(scene, joints, trajectory)
    return torques - link_weights
