"""The pendulum model against the FE model on one planned maneuver (paper Sect. 5.4, Figs. 9-10).

Both models are driven by the same prescribed container motion (the plan's x_P, φ and derivatives):
the FE model by HHT-α time integration (:func:`simulate_fe_transient`), the pendulum model by (8c) and
its reactions (8a)-(8b) (:func:`pendulum_reactions`, static torque removed as the paper does).
The agreement is the NRMSE, RMS(pendulum − FE) / RMS(FE), of force and torque over the whole run
(move and hold), and the slosh is the FE's relative wall elevation Δη against the pendulum model's
elevation output: peak during the move, residual over three first-mode periods after it (DESIGN.md).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from sloshtray.control.pendulum_reactions import PendulumReactions, pendulum_reactions
from sloshtray.control.planner import Plan
from sloshtray.control.slosh_measures import first_mode_period, nrmse, peak_and_residual
from sloshtray.defaults import HHT_ALPHA, STEPS_PER_PERIOD
from sloshtray.identification.fe.transient import FETransientResult, simulate_fe_transient
from sloshtray.identification.pendulum_model import PendulumModel
from sloshtray.records import record_of

SNAPSHOT_FRACTIONS = (
    0.2,
    0.4,
    0.6,
    0.8,
    1.0,
)  # of the move; one more half a first-mode period after


@dataclass(frozen=True)
class ValidationMetrics:
    """The figures of merit of a validation: NRMSEs, elevations [mm], the FE run's settings.

    The pendulum model's elevations are None when it has no elevation output.
    """

    force_nrmse: float
    torque_nrmse: float
    peak_elevation_mm: float
    residual_elevation_mm: float
    pendulum_peak_elevation_mm: float | None
    pendulum_residual_elevation_mm: float | None
    fe_model: str
    fe_dofs: int
    time_step: float  # [s]
    alpha: float
    highest_mode_hz: float
    max_force_n: float
    max_torque_nm: float

    def to_record(self) -> dict[str, Any]:
        """The JSON-ready dict (the metrics of ``sloshtray validate --json``)."""
        return record_of(self)


@dataclass(frozen=True)
class Validation:
    """Both models' responses to one plan, and the figures of merit."""

    plan: Plan
    fe: FETransientResult
    pendulum: PendulumReactions
    metrics: ValidationMetrics

    def to_record(self) -> dict[str, Any]:
        """The plan's task and the metrics, as ``sloshtray validate --json`` writes them."""
        s = self.plan.summary
        task = {
            "method": s.method,
            "distance": s.distance,
            "duration": s.duration,
            "tray_mass": self.plan.tray_mass,
            "pivot_height": s.pivot_height,
            "control_modes": s.control_modes,
            "sample_rate": self.plan.sample_rate,
        }
        return {**task, **self.metrics.to_record()}

    def plot(self, path: str, title: str = "") -> None:
        """Force, torque and elevation of both models (the paper's Fig. 9, lower rows)."""
        from sloshtray.control.validation.plot import plot_validation

        plot_validation(path, self.fe, self.pendulum, self.plan.duration, title)


def _peak_and_residual(
    t: np.ndarray, elevation: np.ndarray, duration: float, period: float
) -> tuple[float, float]:
    """max |Δη| over the points (T, P) during the move and over the residual window."""
    peak, residual = peak_and_residual(t, np.abs(elevation).max(axis=1), duration, period)
    return float(peak), float(residual)


def validate_plan(
    model: PendulumModel,
    fe_model: Any,
    plan: Plan,
    *,
    alpha: float = HHT_ALPHA,
    steps_per_period: int = STEPS_PER_PERIOD,
    route: str = "condensed",
    progress: bool = False,
) -> Validation:
    """Run the FE transient and the pendulum model on ``plan``'s motion and compare them.

    ``fe_model`` is an ``FEModel`` of the container the pendulum model was identified from;
    ``alpha``, ``steps_per_period`` and ``route`` set the HHT-α integration
    (:func:`simulate_fe_transient`); ``progress`` shows its progress bar.
    """
    traj = plan.trajectory
    period = first_mode_period(model)
    points = None if model.elevation is None else model.elevation.points
    snapshot_times = [f * traj.duration for f in SNAPSHOT_FRACTIONS] + [traj.duration + period / 2]
    fe = simulate_fe_transient(
        fe_model,
        traj.t,
        traj.xdd_P,
        traj.phi,
        traj.phidd,
        traj.pivot_height,
        points=points,
        snapshot_times=snapshot_times,
        alpha=alpha,
        steps_per_period=steps_per_period,
        route=route,
        progress=progress,
    )
    pendulum = pendulum_reactions(
        model, traj.t, traj.xdd_P, traj.phi, traj.phidd, traj.pivot_height
    )
    force = np.interp(fe.t, pendulum.t, pendulum.force_x)
    torque = np.interp(fe.t, pendulum.t, pendulum.torque_y)
    peak, residual = _peak_and_residual(fe.t, fe.elevation, traj.duration, period)
    peak_p = residual_p = None
    if pendulum.elevation is not None:
        peak_p, residual_p = _peak_and_residual(
            pendulum.t, pendulum.elevation, traj.duration, period
        )
        peak_p, residual_p = 1e3 * peak_p, 1e3 * residual_p
    metrics = ValidationMetrics(
        force_nrmse=nrmse(fe.force_x, force),
        torque_nrmse=nrmse(fe.torque_y, torque),
        peak_elevation_mm=1e3 * peak,
        residual_elevation_mm=1e3 * residual,
        pendulum_peak_elevation_mm=peak_p,
        pendulum_residual_elevation_mm=residual_p,
        fe_model=fe_model.kind,
        fe_dofs=int(fe_model.n_dofs),
        time_step=float(fe.time_step),
        alpha=float(fe.alpha),
        highest_mode_hz=float(fe.highest_mode_hz),
        max_force_n=float(np.abs(fe.force_x).max()),
        max_torque_nm=float(np.abs(fe.torque_y).max()),
    )
    return Validation(plan=plan, fe=fe, pendulum=pendulum, metrics=metrics)
