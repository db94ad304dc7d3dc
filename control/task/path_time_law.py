"""The time law of a re-timed path: slow in its bends, and leaving the modes the tray cannot control at rest.

A path driven by someone else's timing (a sampled path, :func:`.path.fitted_to_samples`) is re-timed
in its own duration T by u = s(t) whose speed ṡ is a clamped B-spline of degree 9 on ``SEGMENTS``
uniform segments of [0, T] (of degree 2N' + 3 if that is higher, so that every derivative of s
the tray uses, up to 2N' + 3, is continuous); its first and last r + 1 coefficients are zero, so the
derivatives 1..r + 1 of s (r = 2N' + 2, as (29) requires of the flat output) vanish at both ends. The free coefficients minimise, by Gauss-Newton (Levenberg-Marquardt),

    (1/T) ∫ |ÿ|² + (w₃/ω)² |y⃛|² + (w₄/ω²)² |y⁽⁴⁾|² dt  +  μ² Σ_j |(1/T) ∫ ÿ_h e^{−iω_j t} dt|²

for y = c(s(t)): the first term is the flat output's acceleration, tangential s̈|c'| and lateral
ṡ²|c'|²κ, so the speed drops where the curvature κ is high (a bend taken at an even speed is the
largest term); the next two keep the acceleration's changes smooth on the time scale 1/ω of the
highest mode. The last term is the uncontrolled modes' (j > N'): in the linear tray design every
state is a linear combination of y⁽²⁾..y⁽ⁿ⁺²⁾, so an uncontrolled mode's end state is, after
integrating by parts (y's derivatives 1..orders−1 vanish at both ends), a constant times the Fourier
transform of the horizontal ÿ_h at ω_j; the weight μ drives it down (a penalty, not an exact
null: where the other terms pull hard, as at the shortest durations, it stays a few times below
the cruise law's). s(T) = ∫ṡ = 1 holds
exactly: the coefficients move in the null space of that linear condition. The start is the cruise
law (ramp 1/4), the same normalised law for every T (so are the knots); μ is raised from 0 to its
value by ``NULL_STEPS`` (factors ≈ 3), each solve starting from the last: with μ at once the
Levenberg-Marquardt steps crept along the stiff penalty's valley and stopped where the duration
decided (on a 15 mm bend 2.25 s ended at 1.6-1.8 x its neighbours' cost, its deviation 12.2 mm
against 7.6 mm). The Jacobian is by central differences in the 5 orders of s's jet, each sample's
y depending on that sample's jet alone. A speed below zero is penalised (weight 1e3), and a law
whose ṡ still dips below zero anywhere (its exact minimum, not on the samples) is refused.
"""

from __future__ import annotations

from itertools import pairwise
from math import factorial

import numpy as np
from scipy.interpolate import BSpline
from scipy.linalg import null_space
from scipy.optimize import least_squares

from sloshtray.control.task.path import GeometricPath
from sloshtray.control.task.time_law import compose, time_law
from sloshtray.errors import InputError

DEGREE = 9  # of ṡ at least: s is C⁹, every derivative the tray uses up to N' = 3 (2N' + 3 = 9)
SEGMENTS = 24  # of ṡ over the duration
SAMPLES = 400  # quadrature points of the objective
SMOOTHNESS = (3.0, 30.0)  # w₃, w₄
NULL_WEIGHT = 1e4  # μ
NULL_STEPS = (0.0, 3.0, 1e1, 3e1, 1e2, 3e2, 1e3, 3e3, NULL_WEIGHT)  # μ continued
START_RAMP = 0.25
_FORWARD_WEIGHT = 1e3  # on ṡ < 0
_JET_STEP = 1e-6  # of the central differences, relative
_ROUNDING = 1e-9  # ṡ T below zero allowed


def path_time_law(
    path: GeometricPath,
    t: np.ndarray,
    duration: float,
    orders: int,
    zero_derivatives: int,
    uncontrolled: np.ndarray,
    omega: float,
) -> np.ndarray:
    """s(t) and its derivatives 0..orders−1, (orders, T), from 0 to 1 along ``path`` in ``duration``,
    derivatives 1..zero_derivatives + 1 zero at both ends, the horizontal ÿ's content at the
    ``uncontrolled`` frequencies [rad/s] nulled, ``omega`` [rad/s] the smoothing time scale."""
    degree = max(DEGREE, orders - 1)  # s^(orders−1) continuous for any N'
    knots = np.concatenate(
        [np.zeros(degree), np.linspace(0.0, duration, SEGMENTS + 1), np.full(degree, duration)]
    )
    count = knots.size - degree - 1
    free = np.arange(zero_derivatives + 1, count - zero_derivatives - 1)
    times = np.linspace(0.0, duration, SAMPLES)
    rates = _basis(knots, degree, free, times, 5)  # s, ṡ, ... at the samples, per coefficient
    areas = rates[0, -1]  # s(T) per coefficient
    phases = np.exp(-1j * np.outer(uncontrolled, times)) * duration / SAMPLES
    acceleration = path.length / duration**2  # the scale of every residual [m/s²]

    closed = areas / (areas @ areas)  # s(T) = areas · weights = 1 for weights = closed + N z
    others = null_space(areas[None, :])

    per_z = rates @ others  # (5, SAMPLES, free − 1): the jet of s per coordinate z
    weights_of = np.array([1.0, SMOOTHNESS[0] / omega, SMOOTHNESS[1] / omega**2])
    forward = _FORWARD_WEIGHT * acceleration * duration

    def flat(jet: np.ndarray) -> np.ndarray:
        return compose(path.derivatives(np.clip(jet[0], 0.0, 1.0), 5), jet)[2:]

    def jet(z: np.ndarray) -> np.ndarray:
        return rates @ (closed + others @ z)

    def stacked(y: np.ndarray, backward: np.ndarray, weight: float) -> np.ndarray:
        """The residuals from y⁽²⁾..y⁽⁴⁾ (3, SAMPLES, 3) and min(ṡ, 0) (SAMPLES,), or their
        Jacobian from the same per z (a last axis each)."""
        tail = y.shape[3:]
        content = np.einsum("ms,sd...->md...", phases, y[0][:, :2]).reshape(-1, *tail) / duration
        spread = [  # over the samples, as the integrals
            (weights_of.reshape(3, 1, 1, *[1] * len(tail)) * y).reshape(-1, *tail),
            forward * backward,
        ]
        null = weight * np.concatenate([content.real, content.imag])
        return np.concatenate([np.concatenate(spread) / np.sqrt(SAMPLES), null])

    def residuals(z: np.ndarray, weight: float) -> np.ndarray:
        s = jet(z)
        return stacked(flat(s), np.minimum(s[1], 0.0), weight)

    def jacobian(z: np.ndarray, weight: float) -> np.ndarray:
        """Each sample's y depends on that sample's jet of s alone: central differences in the
        jet's 5 orders (all samples at once), chained with the jet's per_z."""
        s = jet(z)
        dy = np.zeros((3, SAMPLES, 3, z.size))  # y⁽²⁾..y⁽⁴⁾ per z
        for j in range(5):
            step = _JET_STEP * max(np.abs(s[j]).max(), 1.0 / duration**j)
            up, down = s.copy(), s.copy()
            up[j] += step
            down[j] -= step
            dy += ((flat(up) - flat(down)) / (2 * step))[..., None] * per_z[j][None, :, None, :]
        return stacked(dy, (s[1] < 0.0)[:, None] * per_z[1], weight)

    cruise = time_law(times, duration, zero_derivatives, 2, START_RAMP)[1]
    start = np.linalg.lstsq(rates[1] @ others, cruise - rates[1] @ closed, rcond=None)[0]
    for weight in NULL_STEPS:
        start = least_squares(residuals, start, jac=jacobian, method="lm", args=(weight,)).x
    weights = closed + others @ start
    coefficients = np.zeros(count)
    coefficients[free] = weights
    slowest = _slowest(BSpline(knots, coefficients, degree))
    if slowest < -_ROUNDING / duration:
        raise InputError(
            f"The task's duration {duration:g} s is too short to re-time the path without stopping "
            f"and going back along it (speed {slowest * path.length:.3g} m/s); choose a longer "
            "'duration'."
        )
    return _basis(knots, degree, free, np.asarray(t, dtype=float), orders) @ weights


def _slowest(speed: BSpline) -> float:
    """The least ṡ over the whole move (not only at the samples): ṡ at the ends of its polynomial
    pieces and at each piece's stationary points, the roots of s̈ (from ṡ's Taylor coefficients
    at the piece's start)."""
    edges = np.unique(speed.t)
    candidates = [edges]
    for left, right in pairwise(edges):
        taylor = [speed(left, nu=j) / factorial(j) for j in range(speed.k + 1)]  # ṡ(left + h)
        slope = np.polynomial.Polynomial(taylor).deriv()
        if np.any(slope.coef):
            h = slope.roots().real  # complex ones' real parts too: a point more does no harm
            candidates.append(left + h[(h > 0) & (h < right - left)])
    return float(speed(np.concatenate(candidates)).min())


def _basis(
    knots: np.ndarray, degree: int, free: np.ndarray, t: np.ndarray, orders: int
) -> np.ndarray:
    """s = ∫ṡ and its derivatives 0..orders−1 at t per free coefficient of ṡ (orders, T, free):
    0 before the move, s(T) after it."""
    count = knots.size - degree - 1
    speed = BSpline(knots, np.eye(count)[:, free], degree)
    duration = knots[-1]
    inside = (t >= 0.0) & (t <= duration)
    out = np.zeros((orders, t.size, free.size))
    out[0] = speed.antiderivative()(np.clip(t, 0.0, duration))
    for k in range(1, orders):
        out[k, inside] = speed(t[inside], nu=k - 1)
    return out
