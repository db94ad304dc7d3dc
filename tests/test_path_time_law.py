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
from scipy.interpolate import BSpline

from sloshtray.control.task.path import fitted_to_samples
from sloshtray.control.task.path_time_law import _slowest, path_time_law
from sloshtray.control.task.time_law import compose, time_law
from sloshtray.errors import InputError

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


def _lateral(path, law, t):
    """|ẏ × ÿ|/|ẏ| of the flat output along ``law``, by finite differences of the curve's points."""
    points = _flat_output(path, law)[0]
    velocity = np.gradient(points, t, axis=0)
    acceleration = np.gradient(velocity, t, axis=0)
    speed = np.maximum(np.linalg.norm(velocity, axis=1), 1e-12)
    return np.linalg.norm(np.cross(velocity, acceleration), axis=1)[5:-5] / speed[5:-5]


def test_the_path_law_rests_at_both_ends_and_slows_in_the_bend(bend):
    t = np.linspace(0.0, DURATION, 4001)
    s = path_time_law(bend, t, DURATION, 8, R, np.array([UNCONTROLLED]), UNCONTROLLED)
    assert s[0, 0] == 0.0 and s[0, -1] == pytest.approx(1.0, abs=1e-12)
    assert np.abs(s[1 : R + 2][:, [0, -1]]).max() == 0.0
    assert s[1].min() >= 0.0
    integral = np.concatenate([[0.0], np.cumsum(0.5 * (s[1, 1:] + s[1, :-1]) * np.diff(t))])
    assert np.abs(integral - s[0]).max() < 1e-6

    cruise = time_law(t, DURATION, R, 8, 0.25)
    assert _lateral(bend, s, t).max() < 0.5 * _lateral(bend, cruise, t).max()

    def content(law):
        horizontal = _flat_output(bend, law)[2][:, :2]
        transform = np.trapezoid(horizontal * np.exp(-1j * UNCONTROLLED * t)[:, None], t, axis=0)
        return np.abs(transform).max() / np.trapezoid(np.linalg.norm(horizontal, axis=1), t)

    assert content(s) < 1e-4 < content(cruise)


def test_the_law_follows_the_duration_continuously(bend):
    """2.24, 2.25, 2.26 s on the bend: the peak lateral acceleration changes with the duration by
    two steps of the same sign within 20 % of each other. Levenberg-Marquardt from the cruise law
    with the Fourier weight at once stopped in another place of its valley at 2.25 s (peaks 1.05,
    0.91, 1.07 m/s²; a fastest search's deviation jumped from 7.6 to 12.2 mm there)."""
    peaks = []
    for duration in (2.24, 2.25, 2.26):
        t = np.linspace(0.0, duration, 2001)
        s = path_time_law(bend, t, duration, 8, R, np.array([UNCONTROLLED]), UNCONTROLLED)
        peaks.append(_lateral(bend, s, t).max())
    first, second = np.diff(peaks)
    assert first * second > 0 and abs(second - first) < 0.2 * abs(first)


@pytest.mark.parametrize("control_modes", [1, 3, 4])
def test_the_law_rests_and_stays_smooth_for_any_number_of_control_modes(control_modes):
    """0.1 m straight in 0.5 s: derivatives 1..2N'+3 of s exactly zero at both ends, and every
    derivative the tray uses (up to 2N'+3) continuous at the law's knots and the integral of the
    next one (trapezoids, fine grid): none is left out (a degree-9 ṡ has no 11th derivative of s)."""
    r, orders, duration = 2 * control_modes + 2, 2 * control_modes + 4, 0.5
    straight = np.linspace(0.0, 0.1, 101)
    path = fitted_to_samples(np.column_stack([straight, 0 * straight, 0 * straight + 0.2]))
    t = np.linspace(0.0, duration, 20001)
    knots = np.linspace(0.0, duration, 25)[1:-1, None] + np.array([-1e-9, 1e-9])
    law = np.concatenate([t, knots.ravel()])
    s = path_time_law(path, law, duration, orders, r, np.array([UNCONTROLLED]), UNCONTROLLED)
    grid, at_knots = s[:, : t.size], s[:, t.size :].reshape(orders, -1, 2)
    assert np.abs(grid[1 : r + 2][:, [0, -1]]).max() == 0.0
    for k in range(1, orders):
        scale = np.abs(grid[k]).max()
        assert np.abs(np.diff(at_knots[k], axis=1)).max() < 1e-5 * scale
        integral = np.concatenate(
            [[0.0], np.cumsum(0.5 * (grid[k, 1:] + grid[k, :-1]) * np.diff(t))]
        )
        assert (
            np.abs(grid[k - 1] - grid[k - 1, 0] - integral).max() < 1e-4 * np.abs(grid[k - 1]).max()
        )


def test_a_law_that_would_go_back_along_the_path_is_refused():
    """0.1 m in 0.1 s with mode 3 (41.3 rad/s, period 0.15 s) to null: ω T < 2π, so no ṡ ≥ 0 has a
    zero Fourier transform there (∫ṡ sin ωt > 0); the law must go back along the path and says so."""
    straight = np.linspace(0.0, 0.1, 101)
    path = fitted_to_samples(np.column_stack([straight, 0 * straight, 0 * straight + 0.2]))
    t = np.linspace(0.0, 0.1, 101)
    with pytest.raises(
        InputError, match=r"^The task's duration 0\.1 s is too short .* 'duration'\.$"
    ):
        path_time_law(path, t, 0.1, 8, R, np.array([UNCONTROLLED]), UNCONTROLLED)


def test_the_speed_check_finds_the_minimum_between_samples():
    """The law's ṡ ≥ 0 check takes the exact minimum of the spline, not its value at samples."""
    knots = np.concatenate([np.zeros(9), np.linspace(0.0, 1.0, 201), np.ones(9)])
    coefficients = np.random.default_rng(0).normal(size=knots.size - 10)
    speed = BSpline(knots, coefficients, 9)
    fine = speed(np.linspace(0.0, 1.0, 400_001)).min()
    assert _slowest(speed) == pytest.approx(fine, abs=1e-7)
    assert _slowest(speed) < speed(np.linspace(0.0, 1.0, 400)).min() - 1e-4
