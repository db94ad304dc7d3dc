"""The linear check: the pendulums' response to a prescribed container motion, by exact discretisation.

Each pendulum of the model obeys (8c), written with the acceleration of the container origin O (the
free-surface centre), ẍ_O = ẍ_P − L_P φ̈, which removes the reference point:

    l_i φ̈_i + 2 ζ_i ω_i l_i φ̇_i + g φ_i = ẍ_O − (L_i + l_i) φ̈ − g φ            [m/s^2]

The container motion is prescribed (it is kinematic, as the robot imposes it), so every pendulum is an
independent second-order system driven by u_i = (ẍ_O − D_i φ̈ − g φ)/l_i. The sampled inputs are held
first-order (linear between samples) and each step is integrated exactly with a matrix exponential.
This is independent of the planner's algebra: it only needs the pendulum parameters and the motion.
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt
from scipy.linalg import expm
from scipy.signal import lfilter

from sloshtray.identification.errors import InputError
from sloshtray.identification.pendulum_model import PendulumModel

_UNIFORM_TOLERANCE = 1e-9  # relative spread of the time steps below which the sampling is uniform


def _hold_step(omega: float, zeta: float, h: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Φ, Γ_a, Γ_b of x_{k+1} = Φ x_k + Γ_a u_k + Γ_b u_{k+1} for x = [φ_i, φ̇_i], u linear over h."""
    block = np.zeros((4, 4))
    block[:2, :2] = [[0.0, 1.0], [-(omega**2), -2.0 * zeta * omega]]
    block[1, 2] = 1.0  # u drives φ̈_i
    block[2, 3] = 1.0  # u grows at the constant rate u̇ = (u_{k+1} − u_k)/h over the step
    step = expm(block * h)
    phi, g_u, g_du = step[:2, :2], step[:2, 2], step[:2, 3] / h
    return phi, g_u - g_du, g_du


def _uniform_response(
    u: np.ndarray, x0: np.ndarray, omega: float, zeta: float, h: float
) -> np.ndarray:
    """States (T, 2) of one pendulum on a uniform grid, as two IIR filters (exact recurrences)."""
    phi, g_a, g_b = _hold_step(omega, zeta, h)
    # With ξ_k = x_k − Γ_b u_k: ξ_{k+1} = Φ ξ_k + (Φ Γ_b + Γ_a) u_k, x_k = ξ_k + Γ_b u_k.
    g_in = phi @ g_b + g_a
    trace, det = np.trace(phi), np.linalg.det(phi)
    denominator = np.array([1.0, -trace, det])
    adjugate = np.array([[phi[1, 1], -phi[0, 1]], [-phi[1, 0], phi[0, 0]]])
    # c (zI − Φ)^{-1} g = (z c g − c adj(Φ) g) / (z² − tr Φ z + det Φ), as a causal filter in 1/z.
    xi0 = x0 - g_b * u[0]
    impulse = np.zeros_like(u)
    impulse[0] = 1.0
    states = np.empty((u.size, 2))
    for row in range(2):
        c = np.eye(2)[row]
        forced = lfilter([0.0, c @ g_in, -(c @ adjugate @ g_in)], denominator, u)
        y0, y1 = c @ xi0, c @ phi @ xi0  # free response from ξ_0 obeys the same recurrence
        free = lfilter([y0, y1 - trace * y0], denominator, impulse)
        states[:, row] = forced + free + g_b[row] * u
    return states


def _stepwise_response(
    u: np.ndarray, x0: np.ndarray, omega: float, zeta: float, steps: np.ndarray
) -> np.ndarray:
    """States (T, 2) of one pendulum on a non-uniform grid, one matrix exponential per step."""
    states = np.empty((u.size, 2))
    states[0] = x0
    for k, h in enumerate(steps):
        phi, g_a, g_b = _hold_step(omega, zeta, float(h))
        states[k + 1] = phi @ states[k] + g_a * u[k] + g_b * u[k + 1]
    return states


def pendulum_response(
    model: PendulumModel,
    t: npt.ArrayLike,
    origin_acceleration: npt.ArrayLike,
    pitch: npt.ArrayLike,
    pitch_acceleration: npt.ArrayLike,
    damping_ratios: npt.ArrayLike | None = None,
    initial: npt.ArrayLike | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """Angles φ_i [rad] and rates φ̇_i [rad/s], both (T, N), of the model's pendulums under (8c).

    ``t`` (T,) [s] strictly increasing; ``origin_acceleration`` ẍ_O [m/s^2], ``pitch`` φ [rad] and
    ``pitch_acceleration`` φ̈ [rad/s^2] are (T,) samples of the prescribed container motion along the
    container's x axis. ``damping_ratios`` ζ_i (N,) default zero; ``initial`` (N, 2) rows [φ_i, φ̇_i]
    at t[0], default rest. Inputs are held first-order between samples and integrated exactly.
    """
    t = np.asarray(t, dtype=float)
    signals = [np.asarray(s, dtype=float) for s in (origin_acceleration, pitch, pitch_acceleration)]
    if t.ndim != 1 or t.size < 2:
        raise InputError(f"The time vector must be one-dimensional with two samples or more, not {t.shape}.")
    for name, s in zip(("origin_acceleration", "pitch", "pitch_acceleration"), signals, strict=True):
        if s.shape != t.shape:
            raise InputError(f"The input '{name}' has shape {s.shape}; the time vector has {t.shape}.")
    steps = np.diff(t)
    if np.any(steps <= 0) or not np.all(np.isfinite(t)):
        raise InputError("The time vector must be finite and strictly increasing.")
    n = model.n_pendulums
    zeta = np.zeros(n) if damping_ratios is None else np.asarray(damping_ratios, float).reshape(n)
    x0 = np.zeros((n, 2)) if initial is None else np.asarray(initial, float).reshape(n, 2)
    acc, phi, phidd = signals
    uniform = np.ptp(steps) <= _UNIFORM_TOLERANCE * steps.mean()
    angles, rates = np.empty((t.size, n)), np.empty((t.size, n))
    for i, (p, omega) in enumerate(zip(model.pendulums, model.natural_frequencies, strict=True)):
        u = (acc - p.mass_depth * phidd - model.g * phi) / p.l
        if uniform:
            states = _uniform_response(u, x0[i], float(omega), float(zeta[i]), float(steps.mean()))
        else:
            states = _stepwise_response(u, x0[i], float(omega), float(zeta[i]), steps)
        angles[:, i], rates[:, i] = states[:, 0], states[:, 1]
    return angles, rates
