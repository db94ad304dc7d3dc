"""The episode's physics: the arm settled under its payload, then the whole move stepped in C.

:func:`settle` holds the start configuration until the arm has sagged under the payload and the
pendulums are at rest; :func:`simulate` steps the open-loop servo references through MuJoCo's
``rollout`` and samples every trace at every physics step (and the bodies' poses for the recording).

MuJoCo holds a step's control over the whole step; :func:`reference_times` says at which instants
of the step each part of the servo reference is sampled so that the integrator follows it to second
order in the step h. A run that goes unstable (MuJoCo's "Nan, Inf or huge value in QACC": it
then resets the state and goes on) is refused in one sentence (:func:`check_stable`).
"""

from __future__ import annotations

import logging

import mujoco
import numpy as np
from mujoco import rollout

from sloshtray.errors import SloshtrayError
from sloshtray.rotations import matrices_from_wxyz, wxyz_from_matrix
from sloshtray.sim.episode.contacts import touching
from sloshtray.sim.episode.glass_part import damping_coefficients
from sloshtray.sim.episode.metrics import BodySamples, EpisodeTraces, liquid_reaction
from sloshtray.sim.episode.resampling import resample, resample_rotations
from sloshtray.sim.episode.scene import Scene
from sloshtray.sim.robot.chain_kinematics import frame_poses
from sloshtray.sim.robot.joint_trajectory import JointTrajectory
from sloshtray.sim.robot.servo import feedforward_ctrl, servo_gains

# Rest before the move: the arm sags under the payload (servo loops settle in ~0.1 s) and the
# pendulums, critically damped meanwhile, come to rest: (1 + ωt)e^{−ωt} < 1e-3 for ω_1 t ≥ 10.
SETTLE_MIN_SECONDS = 0.25
SETTLE_PERIODS = 10.0  # [1/ω_1]
SETTLE_DAMPING_RATIO = 1.0  # pendulum damping during the settling only


def settle(scene: Scene, q_start: np.ndarray, hold_torque: np.ndarray) -> None:
    """Hold q_start while the arm sags under the payload and the (damped) pendulums come to rest."""
    physics, part = scene.physics, scene.part
    scene.set_joint_positions(q_start)
    actuators = physics.bind(scene.actuators)
    kp, _ = servo_gains(physics.model.ptr, actuators.element_id)
    actuators.ctrl = q_start + hold_torque / kp
    hinges = physics.bind(part.hinges_y + part.hinges_x)
    damping = hinges.damping.copy()
    critical = damping_coefficients(part.model, [SETTLE_DAMPING_RATIO] * part.model.n_pendulums)
    hinges.damping = np.concatenate([critical, critical])
    seconds = max(SETTLE_MIN_SECONDS, SETTLE_PERIODS / float(part.model.natural_frequencies.min()))
    m = physics.model.ptr
    flags = m.opt.disableflags
    m.opt.disableflags = flags | mujoco.mjtDisableBit.mjDSBL_SENSOR  # nothing reads them here
    try:
        mujoco.mj_step(m, physics.data.ptr, round(seconds / physics.timestep()))
    finally:
        m.opt.disableflags = flags
    hinges.damping = damping
    physics.data.time = 0.0
    mujoco.mj_forward(physics.model.ptr, physics.data.ptr)


def reference_times(t: np.ndarray, integrator: int) -> np.ndarray:
    """Times (T,) [s] at which the servo reference of the steps starting at t (uniform) is sampled.

    MuJoCo holds step k's control over [t_k, t_k + h]. RK4 evaluates the dynamics across the step,
    so the reference at its midpoint t_k + h/2 is the second-order sample (at t_k the arm lags the
    target by h/2: 0.38 mm on the Martini move at 1 kHz). The semi-implicit Euler steps
    (``implicitfast``, the robots' own) keep the reference at t_k, as they always had.
    """
    if integrator == mujoco.mjtIntegrator.mjINT_RK4:
        return t + 0.5 * (t[1] - t[0])
    return t


def simulate(
    scene: Scene,
    joints: JointTrajectory,
    torques: np.ndarray,
    target_positions: np.ndarray,
    target_rotations: np.ndarray,
    substeps: int,
    direction: np.ndarray,
    pose_rate: float,
    integrator: int | None = None,
) -> tuple[EpisodeTraces, BodySamples | None, float]:
    """Step the physics through the joint trajectory and sample everything at every physics step.

    The servo references are known before the run (open loop: the IK samples interpolated to the
    physics times, with velocity feed-forward), so MuJoCo's ``rollout`` steps the whole episode in C,
    with ``integrator`` (a ``mujoco.mjtIntegrator``; default: the scene's own).
    Row k of every trace is the state at t_k and what MuJoCo computes from it (sensors).
    """
    physics, part = scene.physics, scene.part
    m, d = physics.model.ptr, physics.data.ptr
    actuator_ids = physics.bind(scene.actuators).element_id
    kp, kv = servo_gains(m, actuator_ids)
    steps = (joints.t.size - 1) * substeps
    rows = steps + 1
    t = m.opt.timestep * np.arange(rows)
    own = int(m.opt.integrator)
    integrator = own if integrator is None else int(integrator)
    q_ref = resample(joints.t, joints.q, t)  # the reference at each step's start, as the traces
    servo_ctrl = _servo_ctrl(joints, torques, kp, kv, t, q_ref)
    sampled = reference_times(t, integrator)
    control = np.zeros((rows, m.nu))
    control[:, actuator_ids] = (
        servo_ctrl if sampled is t else _servo_ctrl(joints, torques, kp, kv, sampled)
    )

    state_spec = mujoco.mjtState.mjSTATE_FULLPHYSICS
    initial = np.empty(mujoco.mj_stateSize(m, state_spec))
    mujoco.mj_getState(m, d, initial, state_spec)
    m.opt.integrator = integrator
    warnings = _Warnings()
    mujoco_log = logging.getLogger("absl")  # MuJoCo's warnings: in the refusal, not printed
    mujoco_log.addFilter(warnings)
    try:
        with rollout.Rollout(nthread=0) as runner:
            states, sensordata = runner.rollout(m, d, initial, control[None])
    finally:
        m.opt.integrator = own
        mujoco_log.removeFilter(warnings)
    # state[k] is the state after step k; sensordata[k] was computed from the state before it.
    states = np.vstack([initial[None], states[0, :-1]])
    check_stable(states, t, m.opt.timestep, warnings.messages)
    for message in warnings.messages:  # a stable run's warnings are printed as before
        mujoco_log.warning(message)
    sensordata = sensordata[0]
    qpos, qvel = states[:, 1 : 1 + m.nq], states[:, 1 + m.nq : 1 + m.nq + m.nv]

    pose = [part.position_sensor, part.orientation_sensor]
    liquid = [part.com_sensor, part.velocity_sensor, part.angular_momentum_sensor]
    sensors = physics.bind([*pose, *liquid, *scene.torque_sensors])
    position, orientation, com, com_velocity, angular_momentum, *servo = (
        sensordata[:, a : a + n] for a, n in zip(sensors.adr, sensors.dim, strict=True)
    )
    robot = physics.bind(scene.joints)
    hinges_y, hinges_x = physics.bind(part.hinges_y), physics.bind(part.hinges_x)
    rotation = matrices_from_wxyz(orientation)
    force_limit = scene.robot.max_torque
    torques = _torques_at_reference(
        np.hstack(servo), kp * (control[:, actuator_ids] - servo_ctrl), force_limit
    )
    flange = position - rotation @ (part.tool_rotation.T @ part.tool_position)
    liquid_force, liquid_torque = liquid_reaction(
        t,
        physics.bind(part.liquid).subtreemass,
        m.opt.gravity,
        com,
        com_velocity,
        angular_momentum,
        flange,
    )
    traces = EpisodeTraces(
        t=t,
        direction=np.asarray(direction, dtype=float),
        container_position=position,
        container_rotation=rotation,
        target_position=resample(joints.t, target_positions, t),
        target_rotation=resample_rotations(joints.t, target_rotations, t),
        pendulum_angles=qpos[:, hinges_y.qposadr],
        pendulum_rates=qvel[:, hinges_y.dofadr],
        lateral_angles=qpos[:, hinges_x.qposadr],
        joint_positions=qpos[:, robot.qposadr],
        joint_velocities=qvel[:, robot.dofadr],
        joint_commands=q_ref,
        liquid_force=liquid_force,
        liquid_torque=liquid_torque,
        arm_contacts=touching(m, scene.contact_pairs, qpos).sum(axis=1),
    )
    every = max(1, round(1.0 / (pose_rate * m.opt.timestep))) if pose_rate > 0 else 0
    bodies = _body_poses(m, t[::every], qpos[::every]) if every else None
    return traces, bodies, float((np.abs(torques).max(axis=0) / force_limit).max())


class _Warnings(logging.Filter):
    """Keeps the messages of a logger's records and drops the records."""

    def __init__(self) -> None:
        super().__init__()
        self.messages: list[str] = []

    def filter(self, record: logging.LogRecord) -> bool:
        self.messages.append(record.getMessage())
        return False


def check_stable(states: np.ndarray, t: np.ndarray, timestep: float, warnings: list[str]) -> None:
    """SloshtrayError when a state (T, S) (time first) is not finite or its time is not t (T,)
    [s]: MuJoCo reset an unstable run (its ``warnings`` say why)."""
    bad = ~np.isfinite(states).all(axis=1) | (np.abs(states[:, 0] - t) > 0.5 * timestep)
    if bad.any():
        why = warnings[0].split(". ")[0] if warnings else "a state not finite"
        step = max(int(np.argmax(bad)) - 1, 0)  # the step that left the bad state
        raise SloshtrayError(
            f"The MuJoCo simulation went unstable at t = {t[step]:.4g} s ({why}): "
            "the arm cannot follow this plan with this payload; choose a longer duration or a lighter "
            "glass."
        )


def _torques_at_reference(sensed: np.ndarray, offset: np.ndarray, limit: np.ndarray) -> np.ndarray:
    """Joint torques (T, n) [N m] of the servo at t_k with the reference at t_k: the sensed torque
    (the state at t_k under the step's command) less ``offset``, kp times the command's lead over the
    reference at t_k (none but for RK4's mid-step command); a torque sensed at its limit stays there
    (the servo clipped it), and none is shifted past it."""
    return np.where(np.abs(sensed) >= limit, sensed, np.clip(sensed - offset, -limit, limit))


def _servo_ctrl(
    joints: JointTrajectory,
    torques: np.ndarray,
    kp: np.ndarray,
    kv: np.ndarray,
    t: np.ndarray,
    q_ref: np.ndarray | None = None,
) -> np.ndarray:
    """Servo commands (T, n) [rad] of the reference at times t: the angles with velocity and torque
    feed-forward (``q_ref``: the angles at t, when already resampled)."""
    q = resample(joints.t, joints.q, t) if q_ref is None else q_ref
    qd = resample(joints.t, joints.qd, t)
    return feedforward_ctrl(kp, kv, q, qd) + resample(joints.t, torques, t) / kp


def _body_poses(m: mujoco.MjModel, t: np.ndarray, qpos: np.ndarray) -> BodySamples:
    """World poses of every body with visual geoms at the sampled joint states (forward kinematics)."""
    bodies = sorted({int(b) for b in m.geom_bodyid if b > 0})
    positions, rotations = frame_poses(m, mujoco.mjtObj.mjOBJ_BODY, bodies, qpos)
    return BodySamples(t, bodies, positions, wxyz_from_matrix(rotations))
