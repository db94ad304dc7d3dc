"""SLSQP fit of the equivalent pendulum model to harmonic transfer data, paper Sect. 3, eqs. (12)-(15).

The lengths come from the FE frequencies, l_i = g/ω_i² (12). The remaining parameters
θ = [m0, L0, I0, m_i, L_i] minimise the scaled least-squares objective (14) under m_i ≥ 0, I0 ≥ 0
and Σ m = ρV (15), with ``scipy.optimize.minimize(method="SLSQP")`` and exact gradients. The
optimiser works on θ divided by reference magnitudes (liquid mass, a length ℓ, mℓ²) so that all its
variables are of order one; this changes nothing in the problem. The initial guess is the paper's
(equal masses that fulfil (15c), L_i = L_0 = I_0 = 0), plus any further starts the caller gives (the
pipeline adds the modal estimate); the lowest objective wins. Deterministic. Pitch the data about a point in
or at the liquid (the paper's bottom point B): s_k assume lever arms of order ℓ, and a pitch point
far above the surface (L_P ≫ ℓ) makes H_φφ swamp the objective.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from sloshtray.errors import SloshtrayError
from sloshtray.identification.fit.parameter_vector import model_from_theta, transfer_jacobian
from sloshtray.identification.fit.transfer_data import (
    TransferData,
    TransferScales,
    model_transfer_data,
    relative_errors,
)
from sloshtray.identification.pendulum_model import PendulumModel

# SLSQP stopping tolerance on the objective (14), which is O(1) or below at the optimum
FTOL = 1e-16
MAX_ITERATIONS = 1000


@dataclass(frozen=True)
class PendulumFit:
    """A fitted model with its objective (14) and the relative error of each transfer function."""

    model: PendulumModel
    objective: float
    relative_errors: dict[str, float]  # max |H_p − H_FE| / max |H_FE| over the fit grid
    iterations: int
    message: str
    start: int  # which start won: 0 the paper's initial guess, k the caller's k-th


def pendulum_lengths(mode_omegas: npt.ArrayLike, g: float) -> np.ndarray:
    """l_i = g / ω_i² [m] from the excitable mode frequencies [rad/s], eq. (12)."""
    return g / np.asarray(mode_omegas, dtype=float) ** 2


def initial_theta(liquid_mass: float, n_pendulums: int) -> np.ndarray:
    """The paper's initial guess: equal masses summing to ρV, all depths and I0 zero."""
    masses = np.full(n_pendulums + 1, liquid_mass / (n_pendulums + 1))
    return np.concatenate([[masses[0], 0.0, 0.0], masses[1:], np.zeros(n_pendulums)])


def reference_magnitudes(scales: TransferScales, n_pendulums: int) -> np.ndarray:
    """Magnitudes of θ's entries (mass, length, mass·length²) used to make them dimensionless."""
    m, ell = scales.liquid_mass, scales.length
    return np.concatenate(
        [[m, ell, m * ell**2], np.full(n_pendulums, m), np.full(n_pendulums, ell)]
    )


def fit_pendulum_model(
    data: TransferData,
    lengths: npt.ArrayLike,
    scales: TransferScales,
    density: float,
    starts: Sequence[npt.ArrayLike] = (),
) -> PendulumFit:
    """Minimise (14) subject to (15) for fixed pendulum lengths l_i [m]; ρV = ``scales.liquid_mass``.

    SLSQP starts from the paper's initial guess and from each of ``starts`` (e.g. the modal
    estimate); the lowest objective wins (the first on a tie), so the result is deterministic.
    """
    from scipy.optimize import minimize  # slow to import: only an identification fits

    lengths = np.asarray(lengths, dtype=float)
    n = lengths.size
    g = scales.g
    target = data.stacked() / scales.s[:, None]  # (3, K)
    ref = reference_magnitudes(scales, n)

    def objective(u: np.ndarray) -> tuple[float, np.ndarray]:
        theta = u * ref
        model = model_from_theta(theta, lengths, density, g)
        residual = model_transfer_data(model, data.omega, data.pivot_height).stacked()
        residual = residual / scales.s[:, None] - target
        J = transfer_jacobian(theta, lengths, data.omega, data.pivot_height, g)
        J = J / scales.s[:, None, None] * ref
        return float(np.sum(residual**2)), 2 * np.einsum("kn,knj->j", residual, J)

    mass_entries = np.r_[0, 3 : 3 + n]
    total_mass = {
        "type": "eq",
        "fun": lambda u: np.array([u[mass_entries].sum() - 1.0]),
        "jac": lambda u: np.isin(np.arange(u.size), mass_entries).astype(float)[None, :],
    }
    bounds = [(0.0, None), (None, None), (0.0, None), *[(0.0, None)] * n, *[(None, None)] * n]
    result, winner = None, 0
    for index, theta0 in enumerate([initial_theta(scales.liquid_mass, n), *starts]):
        u0 = _feasible(np.asarray(theta0, dtype=float) / ref, mass_entries)
        trial = minimize(
            objective,
            u0,
            jac=True,
            method="SLSQP",
            bounds=bounds,
            constraints=[total_mass],
            options={"ftol": FTOL, "maxiter": MAX_ITERATIONS},
        )
        if np.all(np.isfinite(trial.x)) and (result is None or trial.fun < result.fun):
            result, winner = trial, index
    if result is None:
        raise SloshtrayError("The SLSQP fit of the pendulum model failed from every start.")
    theta = result.x * ref
    model = model_from_theta(theta, lengths, density, g)
    fitted = model_transfer_data(model, data.omega, data.pivot_height)
    return PendulumFit(
        model=model,
        objective=float(result.fun),
        relative_errors=relative_errors(fitted, data),
        iterations=int(result.nit),
        message=str(result.message),
        start=winner,
    )


def _feasible(u: np.ndarray, mass_entries: np.ndarray) -> np.ndarray:
    """A start inside the bounds with the masses scaled to fulfil (15c) (u is θ / reference)."""
    u = u.copy()
    u[2] = max(u[2], 0.0)
    masses = np.clip(u[mass_entries], 0.0, None)
    u[mass_entries] = masses / masses.sum()
    return u
