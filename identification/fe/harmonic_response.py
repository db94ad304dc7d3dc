"""Harmonic sway and pitch analyses of an FE model: the transfer functions of eq. (13), Sect. 5.2.

Sway x_P = x̂ e^{jωt}: the wall acceleration −ω² x̂ e_x gives f = ρ ω² x̂ force_x. Pitch φ = φ̂ e^{jωt}
about +y through the axis point L_P above the free surface: f = ρ ω² φ̂ torque_y(L_P). With
μ = ω²/g the pressure is p = (K − μ M_s)⁻¹ f, and

    H_xx = F_x/x̂,   H_xφ = M_y/x̂,   H_φx = F_x/φ̂,   H_φφ = M_y/φ̂      [N/m, N, N, N m]

(names as in eq. 11 and ``PendulumModel.transfer_functions``: the first index is the load case's
coordinate of the pendulum model's row). The FE pressure is the dynamic one, so H_φφ has no static part
(eq. 11b). The free-surface elevations η = p/(ρg) per unit x̂ [m/m] and per unit φ̂ [m/rad] are at
``points``; relative to the tilted container the pitch elevation is η + x φ̂. Undamped: all real.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from sloshtray.errors import InputError
from sloshtray.identification.fe.model import FEModel


@dataclass(frozen=True)
class HarmonicResponse:
    """Transfer functions at the angular frequencies ``omega`` [rad/s] (arrays of shape (F,))."""

    omega: np.ndarray
    pivot_height: float
    H_xx: np.ndarray
    H_xphi: np.ndarray
    H_phix: np.ndarray
    H_phiphi: np.ndarray
    points: np.ndarray  # (P, 2) free-surface (x, y) [m]
    eta_sway: np.ndarray  # (F, P) [m/m]
    eta_pitch: np.ndarray  # (F, P) [m/rad]

    @property
    def frequency_hz(self) -> np.ndarray:
        """ω / 2π [Hz]."""
        return self.omega / (2 * np.pi)


def harmonic_response(
    fe_model: FEModel,
    omega: npt.ArrayLike,
    pivot_height: float,
    points: npt.ArrayLike | None = None,
) -> HarmonicResponse:
    """Sway and pitch responses at angular frequencies ω [rad/s], pitch about the axis point L_P [m].

    ``points`` (P, 2) are free-surface (x, y) [m]; default: the wall on the motion axis, (±x, 0).
    Exact (the condensed static part plus the complete surface modal sum, or on a large free surface
    the sparse lowest modes plus their exact remainder series), so the cost of many frequencies is
    little more than one solve.
    """
    omega = np.atleast_1d(np.asarray(omega, dtype=float))
    if omega.ndim != 1 or not np.all(np.isfinite(omega)) or np.any(omega < 0):
        raise InputError("omega must be a 1-D array of finite angular frequencies ≥ 0.")
    if not np.isfinite(pivot_height):
        raise InputError(f"pivot_height must be finite, got {pivot_height!r}.")
    points = fe_model.wall_points if points is None else np.atleast_2d(np.asarray(points, float))
    rho, g = fe_model.density, fe_model.g
    force, torque = fe_model.force_x, fe_model.torque_y(pivot_height)
    elevation = fe_model.elevation_operator(points).toarray().T / (rho * g)
    functionals = np.column_stack([force, torque, elevation])
    loads = np.column_stack([force, torque])
    mu = omega**2 / g
    basis = fe_model.modal_basis(0, reach=float(mu.max(initial=0.0)))
    response = basis.transfer(functionals, loads, mu)
    response *= (rho * omega**2)[:, None, None]
    return HarmonicResponse(
        omega=omega,
        pivot_height=float(pivot_height),
        H_xx=response[:, 0, 0],
        H_xphi=response[:, 1, 0],
        H_phix=response[:, 0, 1],
        H_phiphi=response[:, 1, 1],
        points=points,
        eta_sway=response[:, 2:, 0],
        eta_pitch=response[:, 2:, 1],
    )
