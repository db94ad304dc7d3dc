"""What an episode of a task measured: the slosh of both horizontal axes, the tilt and the tracking.

For an axisymmetric container the m = 1 sloshing field has two components, along the container's x
and y axes. MuJoCo's pendulums swing on two hinges: about y (φ_i of the x axis, the paper's sign) and
about x (minus φ_i of the y axis, whose tilt is about −x); they turn with the container's yaw, the
liquid (and a point mass on two hinges) does not, so the swing is measured in the tilt frame R_t of
R = R_t Rz(ψ) (:func:`~sloshtray.control.task.sampled_motion.tilt_frames`). Each axis is driven by its component of the specific force
f' = R_tᵀ (a_O + g e_z); the pendulum amplitude is
that of the spherical pendulum, √(Σ_axes φ_i² + (φ̇_i/ω_i)²), and the wall elevation is the largest
over the perimeter, hypot(Δη_x, Δη_y). Windows and measures as for the straight line
(:mod:`~sloshtray.control.slosh_measures`).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from sloshtray.control.slosh_measures import (
    amplitude,
    first_mode_period,
    nrmse,
    peak_and_residual,
)
from sloshtray.control.task import sampled_motion
from sloshtray.identification.pendulum_model import PendulumModel
from sloshtray.sim.episode.metrics import EpisodeTraces


class TaskMetrics(dict):
    """The flat record of a task's episode (a dict; ``to_record`` as for the straight line's metrics)."""

    def to_record(self) -> dict[str, Any]:
        """The JSON-ready record."""
        return dict(self)


def axis_states(
    traces: EpisodeTraces, yaw: np.ndarray | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """Pendulum angles and rates (T, N, 2) of the x and y axes of the tilt frame (``yaw`` (T,) [rad]
    of the container, from :func:`sampled_motion.tilt_frames`, when the caller has it).

    MuJoCo's hinges turn with the container's yaw; the swing (φ along the container's x, y) is a
    horizontal vector, turned by Rz(ψ) into the tilt frame, which does not yaw: the frame the linear
    model holds in, since the liquid does not follow a turn about the glass axis.
    """
    if yaw is None:
        _, yaw = sampled_motion.tilt_frames(traces.container_rotation)
    c, s = np.cos(yaw)[:, None], np.sin(yaw)[:, None]
    along_x, along_y = traces.pendulum_angles, -traces.lateral_angles
    angles = np.stack([c * along_x - s * along_y, s * along_x + c * along_y], axis=-1)
    return angles, np.gradient(angles, traces.t, axis=0)


def container_elevations(model: PendulumModel, traces: EpisodeTraces) -> np.ndarray:
    """Δη (T, P, 2) [m] at the model's elevation points of the x field and of the y field of the
    tilt frame, turned back into the container's (yawed) x and y axes, the frame of MuJoCo's hinges
    and of the glass body (the m = 1 field's pair turns as a vector). f' in the tilt frame from
    MuJoCo's container motion (second differences)."""
    assert model.elevation is not None
    tilt, yaw = sampled_motion.tilt_frames(traces.container_rotation)
    angles, _ = axis_states(traces, yaw)
    force = sampled_motion.specific_force(traces.t, traces.container_position, tilt, model.g)
    x, y = (model.elevation.evaluate(angles[..., a], force[:, a], model.g) for a in range(2))
    c, s = np.cos(yaw)[:, None], np.sin(yaw)[:, None]
    return np.stack([c * x + s * y, -s * x + c * y], axis=-1)


def task_record(
    model: PendulumModel,
    traces: EpisodeTraces,
    *,
    summary: dict[str, Any],
    tray_mass: float,
    figures: dict[str, float | None],
    damping_ratios: np.ndarray | None = None,
) -> TaskMetrics:
    """The flat JSON record of a task's episode (keys as for the straight line where they apply;
    ``figures``: :func:`~sloshtray.sim.episode.metrics.run_figures`)."""
    omega, period = model.natural_frequencies, first_mode_period(model)
    duration = float(summary["duration"])
    tilt, yaw = sampled_motion.tilt_frames(traces.container_rotation)
    angles, rates = axis_states(traces, yaw)
    swing = np.hypot(*(amplitude(angles[..., a], rates[..., a], omega) for a in range(2)))
    peak, residual = peak_and_residual(traces.t, swing, duration, period)
    linear, _, force = sampled_motion.sampled_response(
        model,
        traces.t,
        traces.container_position,
        traces.container_rotation,
        damping_ratios,
        initial=np.stack([angles[0], rates[0]], axis=1),
        tilt=tilt,
    )
    eta = sampled_motion.wall_elevation(model, angles, force)  # f' as the linear model takes it
    peak_eta, residual_eta = peak_and_residual(traces.t, eta, duration, period)
    axis = traces.container_rotation[:, :, 2]
    return TaskMetrics(
        task=summary["task"],
        method=summary["method"],
        duration=duration,
        path_length=summary["path_length"],
        turn=summary["turn"],
        tray_mass=tray_mass,
        residual_elevation_mm=1e3 * float(residual_eta),
        peak_elevation_mm=1e3 * float(peak_eta),
        peak_rad=peak.tolist(),
        residual_rad=residual.tolist(),
        max_pitch=float(np.arccos(np.clip(axis[:, 2], -1.0, 1.0)).max()),
        max_deviation_mm=summary["max_deviation_mm"],
        via_deviation_mm=summary["via_deviation_mm"],
        goal_error_mm=1e3
        * float(np.linalg.norm(traces.container_position[-1] - traces.target_position[-1])),
        embedding_rms=nrmse(linear, angles),
        **figures,
    )
