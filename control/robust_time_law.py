"""A rest-to-rest time law whose spectrum vanishes at chosen frequencies: the robust tray's flat output.

The plain law (29) is s = I_τ(r+1, r+1), whose rate ṡ is the symmetric Beta(r+1, r+1) density on [0, T].
The robust law is a combination of such laws of higher orders,

    s(τ) = Σ_k c_k I_τ(r+1+k, r+1+k),   Σ_k c_k = 1,

so it keeps the rest-to-rest conditions (derivatives 1..r zero at both ends) and the symmetry about
T/2. The coefficients are chosen so that the Fourier transform of ṡ vanishes at each nulled frequency
ω_j (and, with ``derivative_zeros``, its derivative with respect to ω too). For a symmetric rate the
transform is e^{−jωT/2} F(ω) with F real, and for Beta(a, a) it is known in closed form:

    F_a(Ω) = Γ(ν+1) (z/2)^(−ν) J_ν(z),   ν = a − 1/2,  z = Ω/2,  Ω = ω T,
    dF_a/dΩ = −½ Γ(ν+1) (z/2)^(−ν) J_{ν+1}(z),

so every condition is one real linear equation in the c_k (see README, "The robust tray").
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from sloshtray.control.rest_to_rest import transition
from sloshtray.errors import InputError

_CONDITION_LIMIT = 1e12  # of the scaled conditions' matrix; beyond it the coefficients are noise


def rate_spectrum(
    order: int, scaled_frequency: npt.ArrayLike, derivative: bool = False
) -> np.ndarray:
    """F_a(Ω) (or dF_a/dΩ): the centred Fourier transform of the Beta(a, a) rate, a = ``order``.

    ``scaled_frequency`` Ω = ω T [rad]; F_a(0) = 1 (the rate integrates to one).
    """
    from scipy.special import gammaln, jv  # only the tray-robust method needs Bessel functions

    omega = np.asarray(scaled_frequency, dtype=float)
    nu = order - 0.5
    z = np.maximum(omega / 2, 1e-300)
    scale = np.exp(gammaln(nu + 1) - nu * np.log(z / 2))
    if derivative:
        return -0.5 * scale * jv(nu + 1, z)
    return scale * jv(nu, z)


def null_coefficients(
    zero_derivatives: int,
    zeros: npt.ArrayLike,
    double_zeros: npt.ArrayLike = (),
) -> np.ndarray:
    """c_k of the law whose rate spectrum F vanishes at each Ω in ``zeros`` (Ω = ω T), and whose
    dF/dΩ vanishes too at each Ω in ``double_zeros``.

    One basis law per condition beyond Σc = 1, orders r+1, r+2, ...; the square system is solved with
    its rows scaled to unit size (the spectra of high-order laws are small at high Ω).
    """
    rows = [(float(w), False) for w in np.ravel(zeros)]
    rows += [(float(w), True) for w in np.ravel(double_zeros)]
    values = [w for w, _ in rows]
    if not np.all(np.isfinite(values)) or min(values, default=1.0) <= 0:
        raise InputError(f"The nulled frequencies ω T must be positive, not {values!r}.")
    orders = zero_derivatives + 1 + np.arange(len(rows) + 1)
    system = [np.ones(orders.size)]
    for w, derivative in rows:
        row = np.array([rate_spectrum(int(a), w, derivative) for a in orders])
        system.append(row / np.abs(row).max())
    matrix = np.vstack(system)
    if np.linalg.cond(matrix) > _CONDITION_LIMIT:
        raise InputError(
            f"The time law cannot null the frequencies ω T = {values} rad: they are too close "
            "together or too low for the move; choose a longer duration."
        )
    return np.linalg.solve(matrix, np.eye(orders.size)[0])


def nulling_transition(
    t: npt.ArrayLike,
    duration: float,
    zero_derivatives: int,
    orders: int,
    coefficients: npt.ArrayLike,
) -> np.ndarray:
    """Σ_k c_k s_{r+k}(t) and its time derivatives 0..orders−1 (orders, T), as ``transition``."""
    return sum(
        c * transition(t, duration, zero_derivatives + k, orders)
        for k, c in enumerate(np.asarray(coefficients, dtype=float))
    )
