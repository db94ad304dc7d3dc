"""The rest-to-rest polynomial (29) of the flat output and its time-shifted sums (input shaping).

s(τ), τ = t / T, rises from 0 to 1 with derivatives 1..r zero at both ends; it is the regularised
incomplete beta function I_τ(r+1, r+1), a polynomial of order 2r + 1 (r = 2N' + 2 gives order 4N'+5).
"""

from __future__ import annotations

from math import comb, factorial

import numpy as np
import numpy.typing as npt


def _regularised_beta(tau: np.ndarray, r: int) -> np.ndarray:
    """I_τ(r+1, r+1) = Σ_{j=r+1}^{2r+1} C(2r+1, j) τ^j (1 − τ)^{2r+1−j} (integer parameters: the
    binomial tail), a sum of positive terms, so no digits cancel."""
    n = 2 * r + 1
    return sum(comb(n, j) * tau**j * (1 - tau) ** (n - j) for j in range(r + 1, n + 1))


def bump_derivative(tau: np.ndarray, r: int, m: int) -> np.ndarray:
    """d^m/dτ^m [τ^r (1 − τ)^r] by Leibniz's rule, a sum of bounded products (no large cancelling
    power-series coefficients, which cost digits in the high derivatives the flat output needs)."""
    total = np.zeros_like(tau)
    for j in range(max(0, m - r), min(m, r) + 1):
        i = m - j  # j derivatives on τ^r, i on (1 − τ)^r
        left = factorial(r) / factorial(r - j) * tau ** (r - j)
        right = (-1) ** i * factorial(r) / factorial(r - i) * (1 - tau) ** (r - i)
        total += comb(m, j) * left * right
    return total


def transition(t: npt.ArrayLike, duration: float, zero_derivatives: int, orders: int) -> np.ndarray:
    """s and its time derivatives d^k s/dt^k, k = 0..orders−1, at t [s]: (orders, T) [1/s^k].

    Before t = 0 the value is 0, after t = duration it is 1; derivatives vanish outside the move.
    The derivatives above r jump at the ends: at t = 0 and t = duration they take their values inside
    the move (the one-sided limits), the ones up to r are exactly zero there. s = I_τ(r+1, r+1) and
    s^(k) = (2r+1)!/(r!)² d^(k−1)/dτ^(k−1) [τ^r (1 − τ)^r] / T^k.
    """
    r = zero_derivatives
    t = np.asarray(t, dtype=float)
    tau = t / duration
    interior = (tau > 0) & (tau < 1)
    closed = (tau >= 0) & (tau <= 1)
    out = np.zeros((orders, t.size))
    out[0, interior] = _regularised_beta(tau[interior], r)
    out[0, tau >= 1] = 1.0
    scale = factorial(2 * r + 1) / factorial(r) ** 2
    for k in range(1, orders):
        inside = closed if k > r else interior
        out[k, inside] = scale * bump_derivative(tau[inside], r, k - 1) / duration**k
    return out


def shaped_transition(
    t: npt.ArrayLike,
    duration: float,
    zero_derivatives: int,
    orders: int,
    amplitudes: npt.ArrayLike = (1.0,),
    delays: npt.ArrayLike = (0.0,),
) -> np.ndarray:
    """Σ_k A_k s(t − t_k): the transition convolved with an impulse sequence (ZV, ZVD), (orders, T)."""
    t = np.asarray(t, dtype=float)
    return sum(
        a * transition(t - d, duration, zero_derivatives, orders)
        for a, d in zip(np.asarray(amplitudes, float), np.asarray(delays, float), strict=True)
    )
