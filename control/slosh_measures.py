"""The slosh measures of DESIGN.md, one definition used by plan, validate, episode, sweep and replay.

- the move is t ≤ T (T the end of the move); the residual window is T ≤ t ≤ T + 3 first-mode periods
  (the end sample belongs to both: the container is at rest there);
- pendulum amplitude √(φ_i² + (φ̇_i/ω_i)²);
- peak = maximum during the move, residual = maximum over the residual window;
- NRMSE = RMS(other − reference) / RMS(reference).
"""

from __future__ import annotations

import math

import numpy as np

from sloshtray.defaults import RESIDUAL_PERIODS
from sloshtray.identification.pendulum_model import PendulumModel


def first_mode_period(model: PendulumModel) -> float:
    """2π/ω_1 [s] of the model's first pendulum."""
    return float(2 * math.pi / model.natural_frequencies[0])


def residual_window(model: PendulumModel) -> float:
    """The residual window's length [s]: RESIDUAL_PERIODS first-mode periods after the move (the
    hold a plan needs for its residual figures)."""
    return RESIDUAL_PERIODS * first_mode_period(model)


def slosh_windows(
    t: np.ndarray, duration: float, first_period: float
) -> tuple[np.ndarray, np.ndarray]:
    """Boolean masks of the move (t ≤ T) and of the residual window (T ≤ t ≤ T + 3 periods)."""
    move = t <= duration
    residual = (t >= duration) & (t <= duration + RESIDUAL_PERIODS * first_period)
    return move, residual


def amplitude(angles: np.ndarray, rates: np.ndarray, omega: np.ndarray) -> np.ndarray:
    """√(φ_i² + (φ̇_i/ω_i)²) [rad], (T, N), of pendulum angles and rates (T, N) at frequencies ω (N,)."""
    return np.hypot(angles, rates / omega)


def peak_and_residual(
    t: np.ndarray, values: np.ndarray, duration: float, first_period: float
) -> tuple[np.ndarray, np.ndarray]:
    """max |values| over the move and over the residual window, per column (0 for an empty window)."""
    move, residual = slosh_windows(t, duration, first_period)
    magnitude = np.abs(values)
    return magnitude[move].max(axis=0, initial=0.0), magnitude[residual].max(axis=0, initial=0.0)


def nrmse(reference: np.ndarray, other: np.ndarray) -> float:
    """RMS(other − reference) / RMS(reference)."""
    return float(np.sqrt(np.mean((other - reference) ** 2) / np.mean(reference**2)))
