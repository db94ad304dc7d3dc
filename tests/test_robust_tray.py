"""The robust tray (tray-robust): its time law, and its insensitivity to a frequency error.

References: the Fourier transform of the time law by numerical quadrature (against the closed form the
design uses), the rest-to-rest conditions of (29), and the independent linear check of the analytic
reference cylinder of DESIGN.md (R 40 mm, h 50 mm) with its first frequency off by ε; the first
frequency of a re-identified shallow cylinder against ω² = g k tanh(k h).
"""

import json

import numpy as np
import pytest
from figure_checks import assert_titled_and_labelled
from scipy.integrate import quad
from scipy.special import jnp_zeros
from scipy.stats import beta
from units_check import assert_units_declared

from sloshtray.control.fill_error import refilled
from sloshtray.control.planner import plan_maneuver
from sloshtray.control.robust_time_law import null_coefficients, nulling_transition, rate_spectrum
from sloshtray.control.sensitivity import insensitivity_band, with_frequency_error
from sloshtray.control.sensitivity_plot import sensitivity_figure
from sloshtray.control.trajectory_check import evaluate_trajectory
from sloshtray.errors import InputError
from sloshtray.identification.analytic import cylinder_model
from sloshtray.identification.geometry.container import load_container
from sloshtray.sim import cli


@pytest.mark.parametrize("order", [7, 10])
@pytest.mark.parametrize("omega", [3.0, 47.0])
def test_rate_spectrum_is_the_fourier_transform_of_the_beta_rate(order, omega):
    def centred(x: float, derivative: bool) -> float:
        weight = -(x - 0.5) * np.sin(omega * (x - 0.5)) if derivative else np.cos(omega * (x - 0.5))
        return beta.pdf(x, order, order) * weight

    for derivative in (False, True):
        numeric = quad(centred, 0, 1, args=(derivative,), limit=400, epsabs=1e-14)[0]
        assert rate_spectrum(order, omega, derivative) == pytest.approx(numeric, abs=1e-12)


def test_nulling_law_is_rest_to_rest_and_its_spectrum_vanishes_where_asked():
    r, duration = 6, 1.6
    omegas = np.array([14.8, 29.6, 38.2])  # the Martini's pendulums [rad/s]
    c = null_coefficients(r, omegas * duration, omegas[:1] * duration)
    t = np.linspace(0, duration, 4001)
    law = nulling_transition(t, duration, r, r + 2, c)
    assert law[0, 0] == 0 and law[0, -1] == pytest.approx(1, abs=1e-13)
    ends = np.abs(law[1 : r + 1][:, [0, -1]]).max() / np.abs(law[1 : r + 1]).max()
    assert ends < 1e-13  # derivatives 1..r vanish at both ends (29)
    rate = law[1]
    weights = np.full(t.size, t[1] - t[0])  # the trapezoid rule: the rate vanishes at both ends
    for w in omegas:
        spectrum = np.sum(weights * rate * np.exp(-1j * w * t))
        assert abs(spectrum) < 1e-9
    derivative = np.sum(weights * rate * t * np.exp(-1j * omegas[0] * t))
    assert abs(derivative) < 1e-9
    plain = np.sum(
        weights * nulling_transition(t, duration, r, 2, [1.0])[1] * np.exp(-1j * omegas[0] * t)
    )
    assert abs(plain) > 1e-3  # the plain law (29) does not vanish there


def test_nulling_refuses_a_frequency_the_move_cannot_null():
    with pytest.raises(InputError, match="cannot null"):
        null_coefficients(6, [1.0, 1.0 + 1e-9])


@pytest.fixture(scope="module")
def cylinder():
    return cylinder_model(0.04, 0.05, 3)


@pytest.fixture(scope="module")
def plans(cylinder):
    return {m: plan_maneuver(cylinder, method=m) for m in ("tray", "tray-robust", "upright")}


def _mode_one(cylinder, plan, error: float) -> float:
    figures = evaluate_trajectory(with_frequency_error(cylinder, error), plan.trajectory)
    return figures["residual_rad"][0]


def test_robust_tray_is_ten_times_below_the_tray_at_one_percent_frequency_error(cylinder, plans):
    for error in (-0.01, 0.01):
        tray = _mode_one(cylinder, plans["tray"], error)
        robust = _mode_one(cylinder, plans["tray-robust"], error)
        assert robust < tray / 10
        elevation = [
            evaluate_trajectory(with_frequency_error(cylinder, error), plans[m].trajectory)[
                "residual_elevation_mm"
            ]
            for m in ("tray", "tray-robust")
        ]
        assert elevation[1] < elevation[0] / 10


def test_robust_tray_residual_has_zero_slope_at_zero_error(cylinder, plans):
    h = 1e-3
    slopes = {}
    for method in ("tray", "tray-robust"):
        values = [_mode_one(cylinder, plans[method], e) for e in (-2 * h, -h, 0.0, h, 2 * h)]
        slopes[method] = (values[3] - values[1]) / (2 * h), values
    # The plain tray: |residual| grows linearly (doubling h doubles it); its slope is finite.
    tray = slopes["tray"][1]
    assert tray[4] / tray[3] == pytest.approx(2, rel=0.05)
    # The robust tray: the residual grows at least quadratically, so its slope at 0 vanishes: the
    # one-sided slope at h is below the plain tray's by more than 1e4 (the check resolves ~1e-12 rad).
    robust = slopes["tray-robust"][1]
    assert robust[4] / robust[3] > 3.5
    assert robust[3] / h < 1e-4 * tray[3] / h
    assert robust[2] < 1e-11


def test_robust_tray_keeps_the_nominal_figures(cylinder, plans):
    robust, tray = plans["tray-robust"].summary, plans["tray"].summary
    assert robust.tray_length == tray.tray_length
    assert robust.residual_elevation_mm < 1e-3 * plans["upright"].summary.residual_elevation_mm


def test_insensitivity_band_interpolates_and_flags_an_open_end():
    errors = np.linspace(-0.1, 0.1, 5)
    reference = np.full(5, 1.0)
    low, high, closed = insensitivity_band(errors, [0.2, 0.04, 0.0, 0.02, 0.04], reference)
    assert low == pytest.approx(-0.05 - 0.05 * (0.01 / 0.16)) and high == 0.1 and not closed
    assert insensitivity_band(errors, [1, 1, 0.06, 1, 1], reference) == (0.0, 0.0, True)


def test_fill_error_that_empties_or_overfills_the_container_is_refused():
    container = load_container("cylinder")
    with pytest.raises(InputError, match="empties the container 'cylinder'"):
        refilled(container, -container.fill_height)
    with pytest.raises(InputError, match="overfills"):
        refilled(container, 1.0)
    deeper = refilled(container, 0.002)
    assert deeper.fill_height == pytest.approx(container.fill_height + 0.002)
    assert deeper.volume > container.volume and deeper.content_hash != container.content_hash
    assert deeper.profile.bottom[1] == pytest.approx(-deeper.fill_height)


SHALLOW = """name = "shallow-cylinder"
kind = "axisymmetric"
profile = [[0.0, 0.0], [0.04, 0.0], [0.04, 0.05]]
fill_height = 0.02
mesh_size = 0.008
"""


def test_robustness_command_reidentifies_at_other_fills(tmp_path, capsys):
    container = tmp_path / "shallow.toml"
    container.write_text(SHALLOW)
    out = tmp_path / "robustness.json"
    args = ["robustness", str(container), "--fill-error", "-0.5,0,0.5", "--frequency-error"]
    args += ["-0.01,0,0.01", "--method", "tray,tray-robust", "--damping", "0", "--json", str(out)]
    assert cli.main(args) == 0
    record = json.loads(out.read_text())
    assert assert_units_declared(out)["fill_errors_mm"] == "mm"
    # The re-identified first frequency against the cylinder's ω² = g k tanh(k h), k = j'_11 / R.
    k = jnp_zeros(1, 1)[0] / 0.04
    exact = [np.sqrt(np.tanh(k * (0.02 + d)) / np.tanh(k * 0.02)) - 1 for d in (-5e-4, 0, 5e-4)]
    assert record["fill_frequency_shift"] == pytest.approx(exact, abs=2e-5)
    tray, robust = (record["methods"][m]["fill"]["0"] for m in ("tray", "tray-robust"))
    assert robust[0] < tray[0] / 10 and robust[2] < tray[2] / 10
    band = record["methods"]["tray-robust"]["insensitivity"]["0"]
    assert band["low"] == -0.01 and band["high"] == 0.01 and not band["closed"]
    fig = sensitivity_figure(record)  # `--plot`'s figure of the curves
    assert_titled_and_labelled(fig, f"Robustness of {container}: 0.45 m in 1.6 s, damping 0")
    assert [ax.get_title() for ax in fig.axes] == [
        "Residual against the frequency error",
        "Residual against the fill error",
    ]
    capsys.readouterr()
    for fill, word in (("-20", "empties"), ("31", "overfills")):
        code = cli.main(
            ["robustness", str(container), "--fill-error", fill, "--json", str(out) + "x"]
        )
        error = capsys.readouterr().err
        assert code == 2 and word in error and error.count("\n") == 1
        assert not (tmp_path / "robustness.jsonx").exists()
