"""The linear check: the pendulums' response to a prescribed container motion, by exact discretisation.

Each pendulum of the model obeys (8c), written with the acceleration of the container origin O (the
free-surface centre), ẍ_O = ẍ_P − L_P φ̈, which removes the reference point:

    l_i φ̈_i + 2 ζ_i ω_i l_i φ̇_i + g φ_i = f − (L_i + l_i) φ̈,     f = ẍ_O − g φ      [m/s^2]

with f the lateral specific force along the container's x axis (at a finite pitch, ẍ_O cos φ −
(z̈_O + g) sin φ: the caller computes it from the motion it has). The container motion is prescribed
(it is kinematic, as the robot imposes it), so every pendulum is an independent second-order system
driven by u_i = (f − D_i φ̈)/l_i. The sampled inputs are held
first-order (linear between samples) and each step is integrated exactly with a matrix exponential.
When the rates of the inputs are given too, a cubic Hermite hold is used instead (error O(h⁴) rather
than O(h²); the planner uses it so that a rest-to-rest residual of 1e-9 rad is resolved at 1 kHz).
This is independent of the planner's algebra: it only needs the pendulum parameters and the motion.
"""

from __future__ import annotations

import functools
from collections.abc import Callable

import numpy as np
import numpy.typing as npt
from scipy.linalg import expm
from scipy.linalg.lapack import dtbtrs

from sloshtray.errors import InputError
from sloshtray.identification.pendulum_model import Pendulum, PendulumModel

_UNIFORM_TOLERANCE = 1e-9  # relative spread of the time steps below which the sampling is uniform

Gammas = list[tuple[np.ndarray, np.ndarray]]


@functools.lru_cache(maxsize=256)
def _hold_step(omega: float, zeta: float, h: float, hermite: bool) -> tuple[np.ndarray, Gammas]:
    """Φ and, per input channel, (Γ_a, Γ_b) of x_{k+1} = Φ x_k + Σ_c (Γ_a v_c,k + Γ_b v_c,k+1).

    x = [φ_i, φ̇_i]. Channels: [u] for the first-order hold (u linear over the step); [u, u̇] for the
    cubic Hermite hold. The step is integrated exactly: for the augmented state [x, u, u', u'', u''']
    with u''' constant, E = expm(M h) gives x(h) = Φ x + E_1 u + E_2 u' + E_3 u'' + E_4 u''' (at the
    step's start), and the hold fixes u', u'', u''' from the samples. Cached: a plan's check, a sweep
    and an episode reuse the same steps (the arrays returned must not be modified).
    """
    block = np.zeros((6, 6))
    block[:2, :2] = [[0.0, 1.0], [-(omega**2), -2.0 * zeta * omega]]
    block[1, 2] = 1.0  # u drives φ̈_i
    block[2, 3] = block[3, 4] = block[4, 5] = 1.0  # the input's Taylor chain
    step = expm(block * h)
    phi, e1, e2, e3, e4 = step[:2, :2], step[:2, 2], step[:2, 3], step[:2, 4], step[:2, 5]
    if not hermite:  # u' = (u_{k+1} − u_k)/h, u'' = u''' = 0
        return phi, [(e1 - e2 / h, e2 / h)]
    # u'' = 6(u_{k+1} − u_k)/h² − (4u̇_k + 2u̇_{k+1})/h, u''' = 12(u_k − u_{k+1})/h³ + 6(u̇_k + u̇_{k+1})/h²
    value = (e1 - 6 * e3 / h**2 + 12 * e4 / h**3, 6 * e3 / h**2 - 12 * e4 / h**3)
    rate = (e2 - 4 * e3 / h + 6 * e4 / h**2, -2 * e3 / h + 6 * e4 / h**2)
    return phi, [value, rate]


def _delayed(v: np.ndarray, lag: int) -> np.ndarray:
    """v_{k−lag} (zero before the start)."""
    out = np.zeros_like(v)
    out[lag:] = v[: v.size - lag]
    return out


def _uniform_response(
    inputs: list[np.ndarray], x0: np.ndarray, omega: float, zeta: float, h: float
) -> np.ndarray:
    """States (T, 2) of one pendulum on a uniform grid, by its exact second-order recurrences."""
    phi, gammas = _hold_step(omega, zeta, h, hermite=len(inputs) == 2)
    # With ξ_k = x_k − Σ Γ_b v_k: ξ_{k+1} = Φ ξ_k + Σ (Φ Γ_b + Γ_a) v_k, x_k = ξ_k + Σ Γ_b v_k.
    trace, det = np.trace(phi), np.linalg.det(phi)
    adjugate = np.array([[phi[1, 1], -phi[0, 1]], [-phi[1, 0], phi[0, 0]]])
    states = sum(np.outer(v, g_b) for v, (_, g_b) in zip(inputs, gammas, strict=True))
    xi0 = x0 - states[0]
    # Each row y of ξ obeys y_k − tr Φ y_{k−1} + det Φ y_{k−2} = d_k (Cayley-Hamilton): the forced
    # part d_k = c g_in v_{k−1} − c adj(Φ) g_in v_{k−2} from c (zI − Φ)^{-1} g_in, the free part
    # from y_0 = c ξ_0, y_1 = c Φ ξ_0. A banded lower-triangular solve is that recursion.
    size = inputs[0].size
    forcing = np.zeros((size, 2))
    for v, (g_a, g_b) in zip(inputs, gammas, strict=True):
        g_in = phi @ g_b + g_a
        forcing += np.outer(_delayed(v, 1), g_in) - np.outer(_delayed(v, 2), adjugate @ g_in)
    forcing[0] += xi0
    forcing[1] += phi @ xi0 - trace * xi0
    band = np.empty((3, size))
    band[0], band[1], band[2] = 1.0, -trace, det
    solved, info = dtbtrs(band, forcing, uplo="L")
    if info != 0:  # a unit diagonal cannot be singular
        raise RuntimeError(f"LAPACK dtbtrs failed (info {info})")
    return states + solved


def _stepwise_response(
    inputs: list[np.ndarray], x0: np.ndarray, omega: float, zeta: float, steps: np.ndarray
) -> np.ndarray:
    """States (T, 2) of one pendulum on a non-uniform grid, one matrix exponential per step."""
    states = np.empty((inputs[0].size, 2))
    states[0] = x0
    for k, h in enumerate(steps):
        phi, gammas = _hold_step(omega, zeta, float(h), hermite=len(inputs) == 2)
        states[k + 1] = phi @ states[k]
        for v, (g_a, g_b) in zip(inputs, gammas, strict=True):
            states[k + 1] += g_a * v[k] + g_b * v[k + 1]
    return states


def _samples(name: str, value: npt.ArrayLike, shape: tuple[int, ...]) -> np.ndarray:
    array = np.asarray(value, dtype=float)
    if array.shape != shape:
        raise InputError(
            f"The input '{name}' has shape {array.shape}; the time vector has {shape}."
        )
    return array


def pendulum_response(
    model: PendulumModel,
    t: npt.ArrayLike,
    specific_force: npt.ArrayLike,
    pitch_acceleration: npt.ArrayLike,
    damping_ratios: npt.ArrayLike | None = None,
    initial: npt.ArrayLike | None = None,
    *,
    input_rates: tuple[npt.ArrayLike, npt.ArrayLike] | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """Angles φ_i [rad] and rates φ̇_i [rad/s], both (T, N), of the model's pendulums under (8c).

    ``t`` (T,) [s] strictly increasing; ``specific_force`` f [m/s^2] (the lateral specific force
    along the container's x axis, ẍ_O − g φ when linearised) and ``pitch_acceleration`` φ̈ [rad/s^2]
    are (T,) samples of the prescribed container motion. ``damping_ratios`` ζ_i (N,) default zero;
    ``initial`` (N, 2) rows [φ_i, φ̇_i] at t[0], default rest. Inputs are held first-order between
    samples and integrated exactly; ``input_rates`` = (ḟ [m/s^3], pitch jerk [rad/s^3]) switches to
    the cubic Hermite hold.
    """
    t = np.asarray(t, dtype=float)
    if t.ndim != 1 or t.size < 2:
        raise InputError(
            f"The time vector must be one-dimensional with two samples or more, not {t.shape}."
        )
    steps = np.diff(t)
    if not np.all(np.isfinite(t)) or np.any(steps <= 0):
        raise InputError("The time vector must be finite and strictly increasing.")
    names = ("specific_force", "pitch_acceleration")
    signals = [
        _samples(k, v, t.shape)
        for k, v in zip(names, (specific_force, pitch_acceleration), strict=True)
    ]
    rates_in = None
    if input_rates is not None:
        rate_names = ("specific_force_rate", "pitch_jerk")
        rates_in = [_samples(k, v, t.shape) for k, v in zip(rate_names, input_rates, strict=True)]
    n = model.n_pendulums
    zeta = np.zeros(n) if damping_ratios is None else np.asarray(damping_ratios, float).reshape(n)
    x0 = np.zeros((n, 2)) if initial is None else np.asarray(initial, float).reshape(n, 2)

    def respond(i: int, pendulum: Pendulum, omega: float) -> np.ndarray:
        rate = None if rates_in is None else pendulum_drive(pendulum, *rates_in)
        drive = pendulum_drive(pendulum, *signals)
        return oscillator_response(t, omega, drive, rate, float(zeta[i]), x0[i])

    states = each_pendulum(model, respond)
    return states[..., 0].copy(), states[..., 1].copy()


def pendulum_drive(
    pendulum: Pendulum, specific_force: np.ndarray, pitch_acceleration: np.ndarray
) -> np.ndarray:
    """u_i = (f − D_i φ̈)/l_i [rad/s²] of (8c) (or its rate, from the rates of f and φ̈)."""
    return (specific_force - pendulum.mass_depth * pitch_acceleration) / pendulum.l


def each_pendulum(
    model: PendulumModel, respond: Callable[[int, Pendulum, float], np.ndarray]
) -> np.ndarray:
    """``respond(i, pendulum, ω_i)`` (T, ...) of every pendulum of ``model``, stacked: (T, N, ...)."""
    pairs = zip(model.pendulums, model.natural_frequencies, strict=True)
    return np.stack([respond(i, p, float(omega)) for i, (p, omega) in enumerate(pairs)], axis=1)


def oscillator_response(
    t: np.ndarray,
    omega: float,
    drive: np.ndarray,
    drive_rate: np.ndarray | None = None,
    zeta: float = 0.0,
    initial: np.ndarray | None = None,
) -> np.ndarray:
    """States [y, ẏ] (T, 2) of ÿ + 2ζω ẏ + ω² y = u(t) on the increasing times t (T,), from
    ``initial`` [y, ẏ] (default rest): u = ``drive`` (T,) held first-order, or with ``drive_rate``
    u̇ (T,) by the cubic Hermite hold, each step integrated exactly."""
    steps = np.diff(t)
    x0 = np.zeros(2) if initial is None else np.asarray(initial, float)
    inputs = [drive] + ([] if drive_rate is None else [drive_rate])
    if np.ptp(steps) <= _UNIFORM_TOLERANCE * steps.mean():
        return _uniform_response(inputs, x0, omega, zeta, float(steps.mean()))
    return _stepwise_response(inputs, x0, omega, zeta, steps)
