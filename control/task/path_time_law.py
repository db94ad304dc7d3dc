"""The time law of a re-timed path: slow in its bends, and leaving the modes the tray cannot control at rest.

A path driven by someone else's timing (a sampled path, :func:`.path.fitted_to_samples`) is re-timed
in its own duration T by u = s(t) whose speed ṡ is a clamped B-spline of degree 9 on ``SEGMENTS``
uniform segments of [0, T]; its first and last ``orders − 1`` coefficients are zero, so the
derivatives 1..orders−1 of s (≥ 1..r, r = 2N' + 2, as (29) requires of the flat output) vanish at both
ends and s is C⁹ between. The free coefficients minimise, by Gauss-Newton (Levenberg-Marquardt),

    ∫ |ÿ|² + (w₃/ω)² |y⃛|² + (w₄/ω²)² |y⁽⁴⁾|² dt  +  μ² Σ_j |∫ ÿ_h e^{−iω_j t} dt|² / (L/T)²

for y = c(s(t)): the first term is the flat output's acceleration, tangential s̈|c'| and lateral
ṡ²|c'|²κ, so the speed drops where the curvature κ is high (a bend taken at an even speed is the
largest term); the next two keep the acceleration's changes smooth on the time scale 1/ω of the
highest mode. The last term is the uncontrolled modes' (j > N'): in the linear tray design every
state is a linear combination of y⁽²⁾..y⁽ⁿ⁺²⁾, so an uncontrolled mode's end state is, after
integrating by parts (y's derivatives 1..orders−1 vanish at both ends), a constant times the Fourier
transform of the horizontal ÿ_h at ω_j; the weight μ drives it to zero. s(T) = ∫ṡ = 1 holds
exactly: the coefficients move in the null space of that linear condition. The start is the cruise
law (ramp 1/4); a speed below zero is penalised (weight 1e3), and a law that still goes back along
the path is refused.
"""

from __future__ import annotations

import numpy as np
from scipy.interpolate import BSpline
from scipy.linalg import null_space
from scipy.optimize import least_squares

from sloshtray.control.task.path import GeometricPath
from sloshtray.control.task.time_law import compose, time_law
from sloshtray.errors import InputError

DEGREE = 9  # of ṡ: s is C⁹, more than the flat output's 2N' + 4 = 8 derivatives need
SEGMENTS = 24  # of ṡ over the duration
SAMPLES = 400  # quadrature points of the objective
SMOOTHNESS = (3.0, 30.0)  # w₃, w₄
NULL_WEIGHT = 1e4  # μ
START_RAMP = 0.25
_FORWARD_WEIGHT = 1e3  # on ṡ < 0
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
    knots = np.concatenate(
        [np.zeros(DEGREE), np.linspace(0.0, duration, SEGMENTS + 1), np.full(DEGREE, duration)]
    )
    count = knots.size - DEGREE - 1
    free = np.arange(zero_derivatives + 1, count - zero_derivatives - 1)
    times = np.linspace(0.0, duration, SAMPLES)
    rates = _basis(knots, free, times, 5)  # s, ṡ, ... at the samples, per coefficient
    areas = rates[0, -1]  # s(T) per coefficient
    phases = np.exp(-1j * np.outer(uncontrolled, times)) * duration / SAMPLES
    acceleration = path.length / duration**2  # the scale of every residual [m/s²]

    closed = areas / (areas @ areas)  # s(T) = areas · weights = 1 for weights = closed + N z
    others = null_space(areas[None, :])

    def residuals(z: np.ndarray) -> np.ndarray:
        s = rates @ (closed + others @ z)
        y = compose(path.derivatives(np.clip(s[0], 0.0, 1.0), 5), s)
        content = (phases @ y[2][:, :2]).ravel() / duration
        spread = [  # over the samples, as the integrals
            y[2].ravel(),
            SMOOTHNESS[0] / omega * y[3].ravel(),
            SMOOTHNESS[1] / omega**2 * y[4].ravel(),
            _FORWARD_WEIGHT * acceleration * duration * np.minimum(s[1], 0.0),
        ]
        null = NULL_WEIGHT * np.concatenate([content.real, content.imag])
        return np.concatenate([np.concatenate(spread) / np.sqrt(SAMPLES), null])

    cruise = time_law(times, duration, zero_derivatives, 2, START_RAMP)[1]
    start = np.linalg.lstsq(rates[1] @ others, cruise - rates[1] @ closed, rcond=None)[0]
    weights = closed + others @ least_squares(residuals, start, method="lm").x
    if (rates[1] @ weights).min() < -_ROUNDING / duration:
        raise InputError(
            f"The path cannot be re-timed in {duration:g} s without stopping and going back "
            "along it; choose a longer duration."
        )
    return _basis(knots, free, np.asarray(t, dtype=float), orders) @ weights


def _basis(knots: np.ndarray, free: np.ndarray, t: np.ndarray, orders: int) -> np.ndarray:
    """s = ∫ṡ and its derivatives 0..orders−1 at t per free coefficient of ṡ (orders, T, free):
    0 before the move, s(T) after it."""
    count = knots.size - DEGREE - 1
    speed = BSpline(knots, np.eye(count)[:, free], DEGREE)
    duration = knots[-1]
    inside = (t >= 0.0) & (t <= duration)
    out = np.zeros((orders, t.size, free.size))
    out[0] = speed.antiderivative()(np.clip(t, 0.0, duration))
    for k in range(1, orders):
        out[k, inside] = speed(t[inside], nu=k - 1)
    return out
