"""The liquid's FE model under a prescribed container motion, integrated in time by HHT-α (paper Sect. 2.1).

The container moves rigidly: its pivot P (a height L_P above the free surface on the axis) along x,
and a pitch φ about +y through P. Linearised, a wall point at (x, z) accelerates by
a = (ẍ_P + (z − L_P) φ̈, 0, −x φ̈), so the wall condition ∂p/∂n = −ρ a·n gives the load

    K p + (1/g) M_s p̈ = ρ ẍ_P(t) · sway_load + ρ φ̈(t) · pitch_load(L_P)

(DESIGN.md signs). M_s is singular: only the free-surface DOFs carry mass, the others are quasi-static,
so this is an index-1 DAE. Applied to it, HHT-α keeps the interior constraint exact at every step and
is therefore exactly HHT-α on the free-surface condensation (:mod:`hht_integrator`): the numerical
damping acts on the sloshing modes only, and damps just the ones the step does not resolve. Two
routes compute that same scheme: "condensed" (default) integrates the decoupled surface modes of
``model.condensation`` and adds the interior's quasi-static share to each output, a few microseconds
a step (on a large free surface: the sparse lowest modes, the higher ones quasi-static); "direct"
steps the sparse DAE itself (one sparse solve a step). The step gives ``steps_per_period`` steps to
the highest mode of interest: by default the third sloshing mode that sway or pitch excites (the
paper's model keeps three, Sect. 5.3).

Outputs per step: the liquid's force F_x and torque M_y about P (eq. 5; dynamic pressure only, so no
static torque), and the relative surface elevation Δη = p/(ρg) + x φ (Sect. 5.4) at chosen points
(default the two wall points on the motion axis) and, at a few instants, over the whole surface.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt
import scipy.sparse as sp
from scipy.interpolate import CubicSpline

from sloshtray.defaults import HHT_ALPHA, STEPS_PER_PERIOD
from sloshtray.errors import InputError
from sloshtray.identification.fe.hht_integrator import HHTIntegrator, time_step
from sloshtray.identification.fe.model import FEModel
from sloshtray.identification.fe.sloshing_modes import model_modes
from sloshtray.identification.fe.sparse_modes import SERIES_REACH
from sloshtray.sizes import check_memory

DEFAULT_MODES_OF_INTEREST = 3
RELEVANT_PARTICIPATION = 1e-4  # relative to the largest participation factor
_SNAPSHOT_ANGLES = 48  # azimuthal resolution of axisymmetric snapshots
_MODE_SEARCH = 40  # modes searched first for the relevant ones (doubled until enough are found)
SPARSE_REACH = 2.0
"""On a large free surface the condensed route integrates the sparse modes up to √SPARSE_REACH x the
highest mode of interest; the higher ones (and the interior) respond quasi-statically."""


@dataclass(frozen=True)
class FETransientResult:
    """Time histories of the FE transient (one row per step) and surface snapshots."""

    t: np.ndarray  # (T,) [s]
    force_x: np.ndarray  # F_x [N]
    torque_y: np.ndarray  # M_y about the pivot [N m]
    points: np.ndarray  # (P, 2) elevation points (x, y) [m]
    elevation: np.ndarray  # (T, P) Δη [m]
    snapshot_times: np.ndarray  # (k,) [s], the steps nearest the requested instants
    snapshot_points: np.ndarray  # (S, 2) (x, y) [m]
    snapshots: np.ndarray  # (k, S) Δη [m]
    time_step: float  # [s]
    alpha: float
    highest_mode_hz: float  # the mode the step resolves


def highest_mode_of_interest(model: FEModel, modes: int = DEFAULT_MODES_OF_INTEREST) -> float:
    """ω [rad/s] of the ``modes``-th relevant sloshing mode (fewer if the model has fewer).

    Relevant: a sway or pitch participation above ``RELEVANT_PARTICIPATION`` of the largest one, so
    that the modes of other symmetries which an unstructured 3-D mesh couples in weakly do not count.
    """
    count = _MODE_SEARCH
    while True:
        found = model_modes(model, count)
        largest = max((mode.participation for mode in found), default=0.0)
        relevant = [m.omega for m in found if m.participation > RELEVANT_PARTICIPATION * largest]
        if len(relevant) >= modes or len(found) < count:
            break
        count *= 2
    if not relevant:
        raise InputError("The FE model has no sloshing mode that sway or pitch excites.")
    return float(relevant[min(modes, len(relevant)) - 1])


def snapshot_operator(model: FEModel) -> tuple[np.ndarray, sp.csr_matrix]:
    """Points (S, 2) covering the free surface and the map p -> p at those points.

    The points are the free-surface DOFs themselves: for the axisymmetric model (p = P(r) cos mθ) the
    DOF radii swept over the azimuth, for a half model the DOFs and their mirror images.
    """
    dofs = np.asarray(model.surface_dofs)
    points = np.asarray(model.surface_points, dtype=float)
    n = model.K.shape[0]
    if model.kind == "axisymmetric":
        order = int(model.azimuthal_order or 0)
        theta = np.linspace(0.0, 2 * np.pi, _SNAPSHOT_ANGLES, endpoint=False)
        r = points[:, 0]
        xy = np.column_stack(
            [np.outer(np.cos(theta), r).ravel(), np.outer(np.sin(theta), r).ravel()]
        )
        weights = np.repeat(np.cos(order * theta), r.size)
        columns = np.tile(dofs, theta.size)
        if order > 0:  # P = 0 on the axis: add the centre once
            xy, weights, columns = (
                np.vstack([xy, [0.0, 0.0]]),
                np.r_[weights, 0.0],
                np.r_[columns, 0],
            )
    elif model.half:
        mirrored = points[:, 1] > 1e-12 * float(np.ptp(points[:, 0]))
        xy = np.vstack([points, points[mirrored] * [1.0, -1.0]])
        columns = np.r_[dofs, dofs[mirrored]]
        weights = np.ones(columns.size)
    else:
        xy, columns, weights = points, dofs, np.ones(dofs.size)
    operator = sp.csr_matrix((weights, (np.arange(columns.size), columns)), shape=(columns.size, n))
    return xy, operator


def _resample(t: np.ndarray, values: np.ndarray, t_new: np.ndarray) -> np.ndarray:
    """Cubic-spline values at t_new; held at the last value beyond t[-1] (the container at rest)."""
    spline = CubicSpline(t, values)
    return np.where(t_new <= t[-1], spline(np.minimum(t_new, t[-1])), values[-1])


def _condensed_run(
    model: FEModel,
    loads: np.ndarray,
    functionals: sp.csr_matrix,
    inputs: np.ndarray,
    dt: float,
    alpha: float,
    progress: bool,
    which: np.ndarray,
    omega_max: float,
) -> tuple[np.ndarray, np.ndarray]:
    """HHT-α on the condensed modes: outputs (T, l) and the surface pressures p_S at steps ``which``.

    With M_SS-orthonormal surface modes φ_n (λ_n = ω_n²/g) the condensed system decouples into
    q̈_n/g + λ_n q_n = φ_n·f̃(t); a functional c then reads cᵀp = Σ (φ_n·c̃) q_n + s_c·u(t), its
    quasi-static part s_c coming from the interior (the identity of ``fe_condensation``). The surface
    pressures are p_S = Σ φ_n q_n. The constant-pressure (zero) mode of a 3-D model carries no sway
    or pitch load and is left out. On a large free surface (``FEModel.modal_basis``) the modes are the
    sparse ones up to √SPARSE_REACH ω_max and s_c also holds the quasi-static share of the others
    (exact at rest; p_S leaves that share out).
    """
    reach = SERIES_REACH * SPARSE_REACH * omega_max**2 / model.g
    basis = model.modal_basis(0, reach=reach)
    keep = ~basis.zero_modes
    lam = basis.eigenvalues[keep]
    modal_loads = basis.modal_loads(loads)[keep]  # (k, 2)
    modal_outputs = basis.modal_loads(functionals.T.toarray())[keep]  # (k, l)
    static = basis.transfer(functionals.T.toarray(), loads, [0.0])[0]  # (l, 2)
    static -= modal_outputs.T @ (modal_loads / lam[:, None])
    integrator = HHTIntegrator(
        sp.identity(lam.size) / model.g, sp.diags_array(lam), modal_loads, dt, alpha=alpha
    )
    q = integrator.run(inputs, progress=progress).y  # (T, k) modal coordinates
    return q @ modal_outputs + inputs @ static.T, q[which] @ basis.modes[:, keep].T


def simulate_fe_transient(
    model: FEModel,
    t: npt.ArrayLike,
    xdd_P: npt.ArrayLike,
    phi: npt.ArrayLike,
    phidd: npt.ArrayLike,
    pivot_height: float,
    *,
    end_time: float | None = None,
    points: npt.ArrayLike | None = None,
    snapshot_times: npt.ArrayLike = (),
    alpha: float = HHT_ALPHA,
    steps_per_period: int = STEPS_PER_PERIOD,
    highest_mode: float | None = None,
    route: str = "condensed",
    progress: bool = False,
) -> FETransientResult:
    """Integrate the FE model from rest under the pivot motion ẍ_P(t), φ(t), φ̈(t) [SI units].

    The motion samples (any grid) are interpolated onto the integrator's grid; after t[-1] (up to
    ``end_time``, default t[-1]) the container stays where the motion ends, with ẍ_P = φ̈ = 0.
    ``highest_mode`` [rad/s] overrides :func:`highest_mode_of_interest` for the step; ``progress``
    shows a progress bar on stderr. ``route``: "condensed" integrates the free-surface modal
    coordinates of the exact condensation (``model.condensation``), "direct" the full sparse DAE;
    both are the same HHT-α scheme and agree to round-off (see the module docstring), except on a
    large free surface, where "condensed" integrates the sparse modes up to √SPARSE_REACH ω_max and
    the others quasi-statically (the wall elevations within ~4e-4 of the complete scheme).
    """
    t = np.asarray(t, dtype=float)
    xdd_P, phi, phidd = (np.asarray(a, dtype=float) for a in (xdd_P, phi, phidd))
    if t.ndim != 1 or t.size < 4 or np.any(np.diff(t) <= 0):
        raise InputError(
            "The motion's time samples t must be at least 4 strictly increasing values."
        )
    if not (xdd_P.shape == phi.shape == phidd.shape == t.shape):
        raise InputError("The motion arrays xdd_P, phi and phidd must have the shape of t.")
    end_time = float(t[-1] if end_time is None else end_time)
    if end_time < t[-1]:
        raise InputError(f"end_time {end_time!r} s lies before the end of the motion {t[-1]!r} s.")
    omega_max = highest_mode_of_interest(model) if highest_mode is None else float(highest_mode)
    dt_max = time_step(omega_max, steps_per_period)
    points = model.wall_points if points is None else np.atleast_2d(np.asarray(points, float))
    samples = np.ceil((end_time - t[0]) / dt_max) + 1
    # 8 B a number: the grid, its inputs and outputs, and the integrator's states, their rates and
    # loads at every step, over the modes (at most one per surface DOF) or every DOF (direct).
    width = model.surface_dofs.size if route == "condensed" else model.K.shape[0]
    check_memory(
        f"An FE transient of {samples:.3g} steps (--steps-per-period {steps_per_period})",
        samples * 8 * (4 + 2 * points.shape[0] + 3 * width),
    )  # 1e11 steps a period ran out of memory part way
    steps = int(samples) - 1
    dt = (end_time - t[0]) / steps
    grid = t[0] + dt * np.arange(steps + 1)
    rho, g = model.density, model.g
    inputs = rho * np.column_stack([_resample(t, xdd_P, grid), _resample(t, phidd, grid)])
    snapshot_xy, snapshot_map = snapshot_operator(model)
    loads = np.column_stack([model.sway_load, model.pitch_load(pivot_height)])
    functionals = sp.vstack(
        [
            sp.csr_matrix(model.force_x[None, :]),
            sp.csr_matrix(model.torque_y(pivot_height)[None, :]),
            model.elevation_operator(points) / (rho * g),
        ]
    ).tocsr()
    which = np.unique(np.searchsorted(grid, np.asarray(snapshot_times, float).ravel() - dt / 2))
    which = which[which <= steps]
    if route == "condensed":
        y, surface = _condensed_run(
            model, loads, functionals, inputs, dt, alpha, progress, which, omega_max
        )
        snapshots = surface @ snapshot_map[:, model.surface_dofs].T / (rho * g)
    elif route == "direct":
        integrator = HHTIntegrator(
            model.M_s / g, model.K, loads, dt, alpha=alpha, differential=model.surface_dofs
        )
        output = sp.vstack([functionals, snapshot_map / (rho * g)]).tocsr()
        y = integrator.run(inputs, output=output, progress=progress).y
        y, snapshots = y[:, : functionals.shape[0]], y[which, functionals.shape[0] :]
    else:
        raise InputError(f"route must be 'condensed' or 'direct', not {route!r}.")
    pitch = _resample(t, phi, grid)
    elevation = y[:, 2:] + pitch[:, None] * points[:, 0]
    snapshots = snapshots + pitch[which, None] * snapshot_xy[:, 0]
    return FETransientResult(
        t=grid,
        force_x=y[:, 0],
        torque_y=y[:, 1],
        points=points,
        elevation=elevation,
        snapshot_times=grid[which],
        snapshot_points=snapshot_xy,
        snapshots=snapshots,
        time_step=dt,
        alpha=alpha,
        highest_mode_hz=omega_max / (2 * np.pi),
    )
