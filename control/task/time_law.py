"""One rest-to-rest time law u = s(t) along a geometric path, and the chain rule to high order.

A path c(u), u in [0, 1], travelled by the rest-to-rest polynomial s(t) of (29) (derivatives 1..r zero
at both ends, r = 2N' + 2) gives the flat-output curve y(t) = c(s(t)). The cruise law instead ramps the
speed ṡ up and down by the polynomial (29) with r − 1 zero derivatives over a fraction ``ramp`` of the
duration each, constant between: derivatives 1..r of s are zero at both ends as well, and the path is
driven at an even speed (1/(T − T_ramp)) in its middle. Its time derivatives follow by
Faà di Bruno's formula, y^(n) = Σ_k c^(k)(s) B_{n,k}(ṡ, s̈, ...), with the partial Bell polynomials
B_{n,k}; every derivative of y up to r is then zero at both ends, as (29) requires of the flat output.
"""

from __future__ import annotations

from math import comb

import numpy as np
from scipy.special import betainc

from sloshtray.control.rest_to_rest import transition


def time_law(
    t: np.ndarray, duration: float, zero_derivatives: int, orders: int, ramp: float | None = None
) -> np.ndarray:
    """s(t) and its derivatives 0..orders−1, (orders, T) from 0 to 1: the polynomial (29), or with
    ``ramp`` (0 < ramp ≤ 1/2) the cruise law whose speed ramps take that fraction of the duration."""
    if ramp is None:
        return transition(t, duration, zero_derivatives, orders)
    return _cruise(np.asarray(t, dtype=float), duration, zero_derivatives, orders, ramp * duration)


def _ramp_integral(t: np.ndarray, ramp: float, r: int) -> np.ndarray:
    """∫_0^t σ for the ramp σ = I_τ(r, r) (τ = t/ramp, 0 before, 1 after): ramp·(τ I_τ(r, r) −
    I_τ(r+1, r)/2), since ∫_0^τ x I'_x(r, r) dx = I_τ(r+1, r)/2; t − ramp/2 after the ramp."""
    tau = np.clip(t / ramp, 0.0, 1.0)
    inside = ramp * (tau * betainc(r, r, tau) - 0.5 * betainc(r + 1, r, tau))
    return np.where(t > ramp, t - 0.5 * ramp, inside)


def _cruise(t: np.ndarray, duration: float, r: int, orders: int, ramp: float) -> np.ndarray:
    """s = v ∫σ with σ(t) = p(t) − p(t − T + T_r), p the ramp (29) with r − 1 zero derivatives over
    T_r, v = 1/(T − T_r): s^(k) = v σ^(k−1), so s^(1..r) vanish at both ends and s(T) = 1."""
    speed = 1.0 / (duration - ramp)
    descent = duration - ramp
    r = max(r, orders - 1)  # every derivative computed continuous at the ramps' ends, not only 1..r
    out = np.zeros((orders, t.size))
    out[0] = speed * (_ramp_integral(t, ramp, r) - _ramp_integral(t - descent, ramp, r))
    if orders > 1:
        sigma = transition(t, ramp, r - 1, orders - 1) - transition(
            t - descent, ramp, r - 1, orders - 1
        )
        out[1:] = speed * sigma
    return out


def bell_polynomials(inner: np.ndarray) -> list[list[np.ndarray]]:
    """B[n][k] (T,) for 0 ≤ k ≤ n < K from the inner derivatives inner[1..K−1] (inner is (K, T)).

    Recurrence B_{n,k} = Σ_{i=1}^{n−k+1} C(n−1, i−1) x_i B_{n−i,k−1}, B_{0,0} = 1.
    """
    orders, samples = inner.shape
    zero, one = np.zeros(samples), np.ones(samples)
    bell = [[one]]
    for n in range(1, orders):
        row = [zero]
        for k in range(1, n + 1):
            total = np.zeros(samples)
            for i in range(1, n - k + 2):
                total = total + comb(n - 1, i - 1) * inner[i] * bell[n - i][k - 1]
            row.append(total)
        bell.append(row)
    return bell


def compose(outer: np.ndarray, inner: np.ndarray) -> np.ndarray:
    """Time derivatives (K, T, d) of c(s(t)) from outer[j] = c^(j)(s(t)) (K, T, d) and inner (K, T)."""
    bell = bell_polynomials(inner)
    result = np.zeros_like(outer)
    result[0] = outer[0]
    for n in range(1, outer.shape[0]):
        for k in range(1, n + 1):
            result[n] += outer[k] * bell[n][k][:, None]
    return result
