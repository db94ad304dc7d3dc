"""Sensitivity curves, as input shaping draws them: residual slosh against a model error.

A planned trajectory is run unchanged (trajectory_check) on models that differ from the one it was
planned on: by a relative error ε of the first frequency (:func:`with_frequency_error`), or identified
at another fill height (fill_error). The insensitivity band of a method is the error interval about
zero in which its residual stays below a fraction (5 %) of the unshaped ``upright`` move's residual at
the same error.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence

import numpy as np
import numpy.typing as npt

from sloshtray.control.trajectory import Trajectory
from sloshtray.control.trajectory_check import evaluate_trajectory
from sloshtray.errors import InputError
from sloshtray.identification.pendulum_model import Pendulum, PendulumModel

MAX_FREQUENCY_ERROR = 10.0  # a first frequency 11 times the model's is another container
INSENSITIVITY_FRACTION = 0.05  # of upright's residual: the band's threshold (input shaping's 5 %)


def with_frequency_error(model: PendulumModel, error: float) -> PendulumModel:
    """The model whose first pendulum swings at ω_1 (1 + ``error``): its rod l_1 → l_1/(1 + ε)²,
    the hinge L_1 kept (the mass moves with the rod), everything else unchanged."""
    if not -1 < error <= MAX_FREQUENCY_ERROR:
        raise InputError(
            f"The frequency error must lie above -1 and at most {MAX_FREQUENCY_ERROR:g} (a first "
            f"frequency {1 + MAX_FREQUENCY_ERROR:g} times the model's), not {error!r}."
        )
    first = model.pendulums[0]
    changed = Pendulum(first.m, first.L, first.l / (1.0 + error) ** 2)
    return dataclasses.replace(model, pendulums=(changed, *model.pendulums[1:]))


def residual_curve(
    trajectory: Trajectory,
    models: Sequence[PendulumModel],
    damping_ratio: float = 0.0,
) -> np.ndarray:
    """Residual wall elevation [mm] of the trajectory on each model (every pendulum damped by ζ)."""
    values = []
    for model in models:
        figures = evaluate_trajectory(model, trajectory, np.full(model.n_pendulums, damping_ratio))
        value = figures["residual_elevation_mm"]
        if value is None:
            raise InputError("The models need an elevation output to measure slosh in mm.")
        values.append(value)
    return np.array(values)


def insensitivity_band(
    errors: npt.ArrayLike, residual: npt.ArrayLike, reference: npt.ArrayLike
) -> tuple[float, float, bool]:
    """(low, high, closed): the error interval about 0 where residual ≤ 5 % of ``reference``.

    The edges are interpolated linearly between grid points; ``closed`` is False when the band runs
    to an end of the grid (then the band is at least that wide). (0, 0, True) if 0 is outside it.
    """
    errors = np.asarray(errors, dtype=float)
    ratio = np.asarray(residual, float) / (INSENSITIVITY_FRACTION * np.asarray(reference, float))
    order = np.argsort(errors)
    errors, ratio = errors[order], ratio[order]
    centre = int(np.argmin(np.abs(errors)))
    if ratio[centre] > 1 or errors[0] > 0 or errors[-1] < 0:
        return 0.0, 0.0, True

    def edge(step: int) -> tuple[float, bool]:
        k = centre
        while 0 <= k + step < errors.size and ratio[k + step] <= 1:
            k += step
        if not 0 <= k + step < errors.size:
            return float(errors[k]), False
        a, b = ratio[k], ratio[k + step]  # a ≤ 1 < b: linear crossing
        return float(errors[k] + (1 - a) / (b - a) * (errors[k + step] - errors[k])), True

    (low, low_closed), (high, high_closed) = edge(-1), edge(+1)
    return low, high, low_closed and high_closed
