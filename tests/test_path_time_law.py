"""The time law of a re-timed path (control/task/path_time_law.py) on a path with one tight bend.

A sampled path: 0.2 m straight, a quarter circle of 15 mm radius (the AntiSloshing ``TRD`` bend at
the anchor's scale), 0.2 m straight, fitted as a task's path CSV is. Checked on a fine grid, apart
from the law's own quadrature: rest at both ends (derivatives 1..r + 1 zero) and s the integral of
ṡ; the lateral acceleration |ẏ × ÿ|/|ẏ| of the flat output (finite differences of the curve's
points) in the bend against the cruise law's at the same duration; the horizontal ÿ's Fourier
transform at the uncontrolled frequency, which decides that mode's end state in the linear design.
"""

import numpy as np
import pytest

from sloshtray.control.task.path import fitted_to_samples
from sloshtray.control.task.path_time_law import path_time_law
from sloshtray.control.task.time_law import compose, time_law

DURATION = 2.0
UNCONTROLLED = 41.3  # [rad/s] mode 3 of cylinder49, beyond the tray's N' = 2
R = 6  # 2N' + 2


@pytest.fixture(scope="module")
def bend():
    straight = np.linspace(0.0, 0.2, 201)
    angle = np.linspace(0.0, np.pi / 2, 25)[1:-1]
    xy = np.concatenate(
        [
            np.column_stack([straight, np.zeros_like(straight)]),
            np.column_stack([0.2 + 0.015 * np.sin(angle), 0.015 * (1 - np.cos(angle))]),
            np.column_stack([np.full_like(straight, 0.215), 0.015 + straight]),
        ]
    )
    return fitted_to_samples(np.column_stack([xy, np.full(len(xy), 0.2)]))


def _flat_output(path, s):
    return compose(path.derivatives(s[0], s.shape[0]), s)


def test_the_path_law_rests_at_both_ends_and_slows_in_the_bend(bend):
    t = np.linspace(0.0, DURATION, 4001)
    s = path_time_law(bend, t, DURATION, 8, R, np.array([UNCONTROLLED]), UNCONTROLLED)
    assert s[0, 0] == 0.0 and s[0, -1] == pytest.approx(1.0, abs=1e-12)
    assert np.abs(s[1 : R + 2][:, [0, -1]]).max() == 0.0
    assert s[1].min() >= 0.0
    integral = np.concatenate([[0.0], np.cumsum(0.5 * (s[1, 1:] + s[1, :-1]) * np.diff(t))])
    assert np.abs(integral - s[0]).max() < 1e-6

    def lateral(law):
        points = _flat_output(bend, law)[0]
        velocity = np.gradient(points, t, axis=0)
        acceleration = np.gradient(velocity, t, axis=0)
        speed = np.maximum(np.linalg.norm(velocity, axis=1), 1e-12)
        return np.linalg.norm(np.cross(velocity, acceleration), axis=1)[5:-5] / speed[5:-5]

    cruise = time_law(t, DURATION, R, 8, 0.25)
    assert lateral(s).max() < 0.5 * lateral(cruise).max()

    def content(law):
        horizontal = _flat_output(bend, law)[2][:, :2]
        transform = np.trapezoid(horizontal * np.exp(-1j * UNCONTROLLED * t)[:, None], t, axis=0)
        return np.abs(transform).max() / np.trapezoid(np.linalg.norm(horizontal, axis=1), t)

    assert content(s) < 1e-4 < content(cruise)
