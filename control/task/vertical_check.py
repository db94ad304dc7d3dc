"""The linear check with the vertical term: the pendulums (8c) in a container that also moves up and down.

In the container frame every restoring term of the model is gravitational, so a vertical acceleration
replaces g by the axial specific force f_z' = g + z̈ (DESIGN.md, turn 2):

    l_i φ̈_i + f_z'(t) φ_i = f_x' − D_i φ̈        (f_x' the exact lateral specific force)

that is ÿ + ω² σ(t) y = u(t) with ω² = g/l_i, σ = f_z'/g and u = (f_x' − D_i φ̈)/l_i. The
time-varying part of the stiffness, σ − σ̄ about its mean over the move, is handled as a forcing,
−ω²(σ − σ̄) y, by Picard iteration on the exact Hermite-hold response of ÿ + ω² σ̄ y
(:func:`~sloshtray.control.pendulum_response.oscillator_response`); the iteration of a linear
Volterra equation converges for any perturbation, here in a few dozen sweeps. After the move the
container rests (σ = 1, u = 0) and the pendulums swing freely. The planner's design for the
time-varying g (:mod:`.varying_gravity`) solves its modal equations with the same function.
"""

from __future__ import annotations

import math

import numpy as np

from sloshtray.control.pendulum_response import each_pendulum, oscillator_response, pendulum_drive
from sloshtray.errors import SloshtrayError
from sloshtray.identification.pendulum_model import Pendulum, PendulumModel

MAX_SWEEPS = 400
TOLERANCE = 1e-10  # relative change of the response between two sweeps


def varying_stiffness_response(
    t: np.ndarray,
    end: int,
    omega: float,
    scale: np.ndarray,
    scale_rate: np.ndarray | None,
    drive: np.ndarray,
    drive_rate: np.ndarray | None,
    guess: np.ndarray | None = None,
    zeta: float = 0.0,
    initial: np.ndarray | None = None,
) -> np.ndarray:
    """States [y, ẏ] (T, 2) of ÿ + 2ζω ẏ + ω² σ(t) y = u(t) from ``initial`` (default rest):
    σ = ``scale`` and u = ``drive`` (T,) over t[0..end] (with their rates: the cubic Hermite hold;
    without: first-order), then free with σ = 1 after it; ``guess`` (end + 1, 2) starts the
    iteration."""
    move = slice(0, end + 1)
    scale = scale[move]
    mean = round(float(scale.mean()), 3)  # any constant is exact; rounded, the steps are cached
    stiffness, shift = omega**2, scale - mean
    hermite = drive_rate is not None and scale_rate is not None
    states = np.zeros((end + 1, 2)) if guess is None else guess
    for _ in range(MAX_SWEEPS):
        extra = drive[move] - stiffness * shift * states[:, 0]
        extra_rate = None
        if hermite:
            extra_rate = drive_rate[move] - stiffness * (
                scale_rate[move] * states[:, 0] + shift * states[:, 1]
            )
        root = math.sqrt(mean)
        new = oscillator_response(
            t[move], omega * root, extra, extra_rate, zeta / root, initial=initial
        )
        change = np.abs(new[:, 0] - states[:, 0]).max()
        states = new
        if change <= TOLERANCE * np.abs(states[:, 0]).max():
            break
    else:
        raise SloshtrayError("The response under the time-varying stiffness did not converge.")
    if t.size == end + 1:
        return states
    rest = np.zeros(t.size - end)
    after = oscillator_response(t[end:], omega, rest, rest, zeta, initial=states[-1])
    return np.vstack([states, after[1:]])


def linear_check_with_vertical(
    model: PendulumModel,
    t: np.ndarray,
    end: int,
    force: np.ndarray,
    force_rate: np.ndarray,
    pitch: np.ndarray,
    axial: np.ndarray,
    axial_rate: np.ndarray,
) -> tuple[np.ndarray, np.ndarray]:
    """Angles and rates (T, N) under f_x' (T,), the pitch (4, T) and the axial specific force f_z' (T,)."""
    g = model.g

    def respond(i: int, pendulum: Pendulum, omega: float) -> np.ndarray:
        drive = pendulum_drive(pendulum, force, pitch[2])
        drive_rate = pendulum_drive(pendulum, force_rate, pitch[3])
        try:
            return varying_stiffness_response(
                t, end, omega, axial / g, axial_rate / g, drive, drive_rate
            )
        except SloshtrayError:
            raise SloshtrayError(
                f"The linear check with the vertical term did not converge for pendulum {i + 1}."
            ) from None

    states = each_pendulum(model, respond)
    return states[..., 0].copy(), states[..., 1].copy()
