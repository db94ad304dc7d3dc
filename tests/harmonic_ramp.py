"""Test helper: a harmonic motion ramped up smoothly from rest, and its steady amplitude afterwards.

An undamped system driven from rest keeps its free oscillations for ever; a slow C³ ramp of the
forcing amplitude excites them only negligibly, so after the ramp the response is the harmonic one.
"""

import numpy as np


def ramped_sine(t: np.ndarray, omega: float, ramp: float) -> tuple[np.ndarray, np.ndarray]:
    """x(t) = s(t/ramp) sin ωt with the C³ smoothstep s, and its exact second derivative ẍ(t)."""
    tau = np.clip(t / ramp, 0.0, 1.0)
    s = tau**4 * (35 - 84 * tau + 70 * tau**2 - 20 * tau**3)
    ds = 140 * tau**3 * (1 - tau) ** 3 / ramp
    dds = 420 * tau**2 * (1 - tau) ** 2 * (1 - 2 * tau) / ramp**2
    sin, cos = np.sin(omega * t), np.cos(omega * t)
    return s * sin, dds * sin + 2 * ds * omega * cos - s * omega**2 * sin


def steady_amplitude(
    t: np.ndarray, y: np.ndarray, omega: float, start: float, free: tuple[float, ...] = ()
) -> tuple[float, float]:
    """Least-squares (in-phase, quadrature) amplitudes of y ≈ a sin ωt + b cos ωt for t > start.

    ``free`` [rad/s]: natural frequencies whose (small) leftover free oscillations are fitted too.
    """
    window = t > start
    frequencies = np.array([omega, *free])
    phase = np.outer(t[window], frequencies)
    basis = np.hstack([np.sin(phase), np.cos(phase)])
    coefficients, *_ = np.linalg.lstsq(basis, y[window], rcond=None)
    return float(coefficients[0]), float(coefficients[len(frequencies)])
