"""What an episode measured, reduced to the flat record of the issue (slosh, tracking, speed, timing).

All slosh measures follow DESIGN.md: the amplitude of pendulum i is √(φ_i² + (φ̇_i/ω_i)²), the
elevation Δη comes from the model's surface-elevation output at the wall points on the motion axis,
``peak_*`` is the maximum during the move and ``residual_*`` the maximum over the three first-mode
periods after it. The pendulum angles are MuJoCo's hinge angles about the container's y axis (the
paper's φ_i, relative to the container axis); the container motion is the one MuJoCo produced. An
episode that stops early in the residual window (``EpisodeOptions.simulated_hold``, a sweep's) takes
the rest of the window as the free swing of (8c) from MuJoCo's last state (:func:`free_swing`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from sloshtray.control.pendulum_response import pendulum_response
from sloshtray.control.slosh_measures import amplitude, first_mode_period, peak_and_residual
from sloshtray.control.task.sampled_motion import second_difference
from sloshtray.defaults import RESIDUAL_PERIODS
from sloshtray.identification.pendulum_model import PendulumModel
from sloshtray.records import record_of
from sloshtray.rotations import rotation_angles


@dataclass(frozen=True)
class EpisodeTraces:
    """Samples of one episode at every physics step (T rows); world frame unless said otherwise.

    ``direction`` is the horizontal unit vector of the motion (the container's x axis); the pitch
    axis is e_z × direction. Accelerations are second differences of the sampled container pose: with
    stiff servos under ``implicitfast`` the velocity update is implicit, so MuJoCo's explicit
    ``qacc`` (and its acceleration sensors) differ from the motion the integrator actually produces.
    ``liquid_force`` and ``liquid_torque`` are the liquid's reaction on the container [N], [N m],
    the torque about the flange centre (where the robot feels it), from ``liquid_reaction``.
    """

    t: np.ndarray  # (T,) [s]
    direction: np.ndarray  # (3,)
    container_position: np.ndarray  # (T, 3) [m]
    container_rotation: np.ndarray  # (T, 3, 3) container → world
    target_position: np.ndarray  # (T, 3) [m] planned container origin at the same times
    target_rotation: np.ndarray  # (T, 3, 3)
    pendulum_angles: np.ndarray  # (T, N) [rad] hinges about the container y axis, φ_i
    pendulum_rates: np.ndarray  # (T, N) [rad/s]
    lateral_angles: np.ndarray  # (T, N) [rad] hinges about the container x axis
    joint_positions: np.ndarray  # (T, 6) [rad] measured
    joint_velocities: np.ndarray  # (T, 6) [rad/s] measured
    joint_commands: np.ndarray  # (T, 6) [rad] IK reference in force at that step
    liquid_force: np.ndarray  # (T, 3) [N]
    liquid_torque: np.ndarray  # (T, 3) [N m]
    arm_contacts: np.ndarray  # (T,) contacts of the arm's collision geoms

    @property
    def pitch(self) -> np.ndarray:
        """Container pitch φ [rad] about the pitch axis: the axis tilts towards +direction for φ > 0."""
        axis = self.container_rotation[:, :, 2]
        return np.arctan2(axis @ self.direction, axis[:, 2])

    def specific_force(self, g: float) -> np.ndarray:
        """f [m/s²] under gravity ``g``: the lateral specific force along the container's own x axis, ẍ_O − g sin φ.

        The input of (8c) that stays right at a finite pitch: in the container frame a pendulum feels
        the acceleration of the origin along the tilted x axis minus gravity's share g sin φ. The
        horizontal component and g φ instead would add ẍ(1 − cos φ) and g(φ − sin φ), which at the
        tray's pitch (0.2 rad) are as large as what the tray cancels in mode 1.
        """
        acceleration = second_difference(self.container_position, self.t)
        along = np.einsum("ti,ti->t", acceleration, self.container_rotation[:, :, 0])
        return along - g * np.sin(self.pitch)

    @property
    def pitch_acceleration(self) -> np.ndarray:
        """φ̈ [rad/s²] about the pitch axis."""
        return second_difference(self.pitch, self.t)


@dataclass(frozen=True)
class BodySamples:
    """World poses of bodies (ids) at times t: positions (T, B, 3), quaternions (T, B, 4) (w, x, y, z)."""

    t: np.ndarray
    bodies: list[int]
    positions: np.ndarray
    quaternions: np.ndarray


def liquid_reaction(
    t: np.ndarray,
    mass: float,
    gravity: np.ndarray,
    com: np.ndarray,
    com_velocity: np.ndarray,
    angular_momentum: np.ndarray,
    point: np.ndarray,
) -> tuple[np.ndarray, np.ndarray]:
    """Force [N] and torque about ``point`` [N m] of the liquid on its container, (T, 3) each, world.

    Newton-Euler for the liquid bodies (frozen mass and pendulums), whose only other load is gravity:
    the container exerts F_c = dP/dt − m g and, about a moving point A, τ_c = dL_A/dt + v_A × P −
    (r − r_A) × m g, with P = m v the momentum, r the centre and L_A = L + (r − r_A) × P. The liquid's
    reaction is the negative. Derivatives are central differences of the sampled states: MuJoCo's
    force sensors use the explicit accelerations, which under ``implicitfast`` with stiff servos
    differ from the motion the integrator produces by 20 % here.
    """
    momentum = mass * com_velocity
    weight = mass * np.asarray(gravity, dtype=float)
    lever = com - point
    moment = angular_momentum + np.cross(lever, momentum)
    force_on_liquid = np.gradient(momentum, t, axis=0) - weight
    torque_on_liquid = (
        np.gradient(moment, t, axis=0)
        + np.cross(np.gradient(point, t, axis=0), momentum)
        - np.cross(lever, weight)
    )
    return -force_on_liquid, -torque_on_liquid


def position_errors(traces: EpisodeTraces) -> np.ndarray:
    """|p − p_target| [m] of the container origin at every sample."""
    return np.linalg.norm(traces.container_position - traces.target_position, axis=1)


def orientation_errors(traces: EpisodeTraces) -> np.ndarray:
    """Rotation angle [rad] between the container's actual and target orientation at every sample."""
    return rotation_angles(traces.target_rotation, traces.container_rotation)


def surface_elevation(model: PendulumModel, traces: EpisodeTraces) -> np.ndarray:
    """Δη [m] at the model's elevation points, (T, P), from MuJoCo's angles and container motion."""
    if model.elevation is None:
        raise ValueError("the pendulum model has no surface-elevation output")
    return model.elevation.evaluate(traces.pendulum_angles, traces.specific_force(model.g), model.g)


def linear_prediction(
    model: PendulumModel, traces: EpisodeTraces, damping_ratios: np.ndarray | None = None
) -> np.ndarray:
    """φ_i (T, N) of the linear model (8c) driven by the container motion MuJoCo produced.

    It starts from MuJoCo's pendulum state at the first sample (the settled rest of the episode).
    """
    angles, _ = pendulum_response(
        model,
        traces.t,
        traces.specific_force(model.g),
        traces.pitch_acceleration,
        damping_ratios=damping_ratios,
        initial=np.column_stack([traces.pendulum_angles[0], traces.pendulum_rates[0]]),
    )
    return angles


def free_swing(
    model: PendulumModel,
    traces: EpisodeTraces,
    until: float,
    damping_ratios: np.ndarray | None = None,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Times (K,) [s] after the last sample up to ``until`` (at the traces' step), and the pendulum
    angles and rates (K, N) there: the free oscillation of (8c), the container at rest, from MuJoCo's
    last state (its amplitude √(φ_i² + (φ̇_i/ω_i)²) decays only by the damping ratios)."""
    step = float(traces.t[1] - traces.t[0])
    t = traces.t[-1] + step * np.arange(max(0, math.ceil((until - traces.t[-1]) / step)) + 1)
    n = model.n_pendulums
    if t.size < 2:
        return t[1:], np.empty((0, n)), np.empty((0, n))
    rest = np.zeros(t.size)
    initial = np.column_stack([traces.pendulum_angles[-1], traces.pendulum_rates[-1]])
    angles, rates = pendulum_response(model, t, rest, rest, damping_ratios, initial=initial)
    return t[1:], angles[1:], rates[1:]


def embedding_errors(simulated: np.ndarray, linear: np.ndarray) -> tuple[float, np.ndarray]:
    """RMS of MuJoCo − linear angles relative to the RMS of the linear ones: all together, per pendulum."""
    difference = simulated - linear
    overall = float(np.sqrt(np.mean(difference**2) / np.mean(linear**2)))
    per_pendulum = np.sqrt(np.mean(difference**2, axis=0) / np.mean(linear**2, axis=0))
    return overall, per_pendulum


@dataclass(frozen=True)
class EpisodeMetrics:
    """The figures of one episode (the flat record of ``sloshtray episode --json``).

    Lengths in the unit their name ends in (``_mm``, ``_mrad``), angles [rad], per-pendulum values
    (N,) in pendulum order, times [s]; ratios are against the UR3e's limits.
    """

    method: str
    distance: float
    duration: float
    tray_mass: float
    residual_elevation_mm: float
    peak_elevation_mm: float
    peak_rad: np.ndarray
    residual_rad: np.ndarray
    max_pitch: float
    max_lateral_rad: float
    max_tracking_error_mm: float
    max_orientation_error_mrad: float
    max_reference_error_mm: float | None
    max_reference_orientation_error_mrad: float | None
    max_joint_speed_ratio: float
    max_joint_speed: float
    embedding_rms: float | None
    embedding_rms_per_pendulum: np.ndarray | None
    sim_seconds: float
    wall_seconds: float
    real_time_factor: float
    max_torque_ratio: float
    arm_contact_seconds: float | None
    physics_rate_hz: float
    physics_real_time_factor: float

    def to_record(self) -> dict[str, Any]:
        """The JSON-ready dict."""
        return record_of(self)


def run_figures(
    traces: EpisodeTraces,
    *,
    joint_speed_ratio: float,
    torque_ratio: float,
    physics_rate: float,
    physics_seconds: float,
    wall_seconds: float,
    reference_errors: tuple[float, float] | None,
) -> dict[str, float | None]:
    """The tracking, joint and timing figures of any episode (fields of :class:`EpisodeMetrics`);
    ``reference_errors`` [m, rad]: the servo reference's largest tool pose error (run.reference_errors).

    Without ``reference_errors`` (a sweep's episode) their figures are None.
    """
    sim_seconds = float(traces.t[-1] - traces.t[0])
    position, orientation = (None, None) if reference_errors is None else reference_errors
    return {
        "max_tracking_error_mm": 1e3 * float(position_errors(traces).max()),
        "max_orientation_error_mrad": 1e3 * float(orientation_errors(traces).max()),
        "max_reference_error_mm": None if position is None else 1e3 * position,
        "max_reference_orientation_error_mrad": None if orientation is None else 1e3 * orientation,
        "max_joint_speed_ratio": joint_speed_ratio,
        "max_joint_speed": float(np.abs(traces.joint_velocities).max()),
        "sim_seconds": sim_seconds,
        "wall_seconds": wall_seconds,
        "real_time_factor": sim_seconds / wall_seconds if wall_seconds > 0 else float("inf"),
        "max_torque_ratio": torque_ratio,
        # Time the arm touched itself or the table (0: the collision capsules never met).
        "arm_contact_seconds": float(np.count_nonzero(traces.arm_contacts))
        * sim_seconds
        / max(1, traces.t.size - 1),
        "physics_rate_hz": physics_rate,
        "physics_real_time_factor": sim_seconds / physics_seconds,
    }


def episode_record(
    model: PendulumModel,
    traces: EpisodeTraces,
    *,
    move_duration: float,
    distance: float,
    tray_mass: float,
    method: str,
    figures: dict[str, float | None],
    damping_ratios: np.ndarray | None = None,
    swing_on: bool = False,
    embedding: bool = True,
) -> EpisodeMetrics:
    """The metrics of one episode (see :class:`EpisodeMetrics`).

    ``embedding_rms`` is the RMS of MuJoCo's φ_i minus the linear model's, relative
    to the RMS of the linear model's, over the simulated episode and all pendulums. ``swing_on``:
    the residual window goes on past the traces as the :func:`free_swing` (Δη = C φ there).
    ``embedding`` False leaves the embedding out (None).
    """
    period, omega = first_mode_period(model), model.natural_frequencies
    t = traces.t
    angles = amplitude(traces.pendulum_angles, traces.pendulum_rates, omega)
    elevation = np.abs(surface_elevation(model, traces)).max(axis=1)
    if swing_on:
        end = move_duration + RESIDUAL_PERIODS * period
        t_free, free_angles, free_rates = free_swing(model, traces, end, damping_ratios)
        assert model.elevation is not None  # surface_elevation has checked it
        free_elevation = model.elevation.evaluate(free_angles, np.zeros(t_free.size), model.g)
        t = np.concatenate([t, t_free])
        angles = np.vstack([angles, amplitude(free_angles, free_rates, omega)])
        elevation = np.concatenate([elevation, np.abs(free_elevation).max(axis=1, initial=0.0)])
    peak_rad, residual_rad = peak_and_residual(t, angles, move_duration, period)
    peak_eta, residual_eta = peak_and_residual(t, elevation, move_duration, period)
    embedding_rms, embedding_each = None, None
    if embedding:
        linear = linear_prediction(model, traces, damping_ratios)
        embedding_rms, embedding_each = embedding_errors(traces.pendulum_angles, linear)
    return EpisodeMetrics(
        method=method,
        distance=distance,
        duration=move_duration,
        tray_mass=tray_mass,
        residual_elevation_mm=1e3 * float(residual_eta),
        peak_elevation_mm=1e3 * float(peak_eta),
        peak_rad=peak_rad,
        residual_rad=residual_rad,
        max_pitch=float(np.abs(traces.pitch).max()),
        max_lateral_rad=float(np.abs(traces.lateral_angles).max()),
        embedding_rms=embedding_rms,
        embedding_rms_per_pendulum=embedding_each,
        **figures,
    )
