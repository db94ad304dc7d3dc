"""sloshtray replay against the measured AntiSloshing heights (the shipped subset in assets/data)."""

from __future__ import annotations

import json

import numpy as np
import pytest
from figure_checks import assert_titled_and_labelled
from scipy.spatial.transform import Rotation
from units_check import assert_units_declared

import sloshtray as st
from sloshtray.errors import InputError
from sloshtray.identification.analytic import cylinder_frequencies, cylinder_model
from sloshtray.identification.model_source import load_model
from sloshtray.resources import asset_path
from sloshtray.sim.cli import main
from sloshtray.sim.replay.drive import replay
from sloshtray.sim.replay.measured_trace import MeasuredTrace, load_trace
from sloshtray.sim.replay.plot import summary_figure, trace_figure
from sloshtray.sim.replay.stokes_damping import (
    fit_decay,
    mikishev_dorozhkin_damping,
    stokes_damping,
)
from sloshtray.sim.replay.time_alignment import align
from sloshtray.sim.replay.trace_comparison import compare

TRACES = asset_path("data", "antisloshing", "traces")
R, H = 0.049, 0.078  # the experiment's cylinder (data README)


def trace(stem: str):
    return load_trace(TRACES / f"{stem}_trajectory.csv", TRACES / f"{stem}_height.csv")


@pytest.fixture(scope="module")
def model():
    """The cylinder49 preset, identified by FE (cached for the session)."""
    return load_model("cylinder49")


@pytest.fixture(scope="module")
def stokes():
    return stokes_damping(R, H, 3)


def comparison_of(model, stokes, stem):
    measured = trace(stem)
    prediction = replay(model, measured, 0.0, stokes)
    return prediction, compare(measured, prediction, float(model.natural_frequencies[0]))


@pytest.mark.parametrize(
    "stem", ["LE_3D_0m_5.3s_900deg", "TRD_3D_0.3m_3s_270deg", "Tilt_RD_3D_0.3m_7.5s_20deg"]
)
def test_preset_reproduces_the_measured_free_decay_frequency(model, stokes, stem):
    """The first mode of the identified preset and of the closed form lie within 2 % of the frequency
    fitted to the measured decay after the motion (the measured one is ~0.8 % lower: weak
    nonlinear softening at h/R = 1.6, and the nominal 60 fps)."""
    _, c = comparison_of(model, stokes, stem)
    measured = c.decay_frequency_measured_hz
    assert measured is not None and c.decay_window > 5.0
    analytic = cylinder_frequencies(R, H, 1)[0] / (2 * np.pi)
    assert abs(c.model_frequency_hz / measured - 1) < 0.02
    assert abs(analytic / measured - 1) < 0.02
    # and the predicted decay oscillates at the model's frequency (the fit is not circular)
    assert abs(c.decay_frequency_predicted_hz / c.model_frequency_hz - 1) < 2e-3


@pytest.mark.parametrize(
    ("stem", "ratio_band", "nrmse_bound"),
    [("TRD_3D_0.3m_3s_270deg", (0.8, 1.1), 0.70), ("Tilt_LE_3D_0m_6.5s_20deg", (1.1, 1.4), 0.60)],
)
def test_smallest_peaks_agree_within_the_linear_bound(model, stokes, stem, ratio_band, nrmse_bound):
    """On the two smallest-peak traces (18.1 and 18.5 mm), the linear prediction's peak lies within the
    band measured for it and the NRMSE during the motion stays below the bound.

    Measured with this model: TRD_3D 3 s, peak ratio 0.90, NRMSE 0.60; Tilt_LE 20°, ratio 1.30, NRMSE
    0.48. The bands leave about ±0.1 for numerical changes and no more. The agreement cannot be
    tighter: at η/R ≈ 0.4 the wave is already nonlinear (steepened crests, swirl under the yaw), the
    measured height is a triangulated 'top of the liquid' with ~1 mm noise and a bias below 5 mm
    (data README, caveat 3), and the trajectory is a plan, not a measurement. A sign error in the
    roll moves the Tilt_LE ratio out of its band (checked: flipping the roll sign gives 1.80 and an
    NRMSE of 0.84).
    """
    _, c = comparison_of(model, stokes, stem)
    ratio = c.peak_predicted / c.peak_measured
    assert ratio_band[0] < ratio < ratio_band[1]
    assert c.nrmse_motion < nrmse_bound
    assert c.alignment_correlation > 0.85


def test_alignment_recovers_a_known_shift(model, stokes):
    """A real trace, its clock moved by a known amount: the fitted shift moves by exactly that. A 60 Hz
    resampling of the prediction delayed by a known shift comes back to 1e-5 s without noise, and
    within one video frame (1/60 s) with 0.5 mm of noise (the measured noise std is 0.2-0.7 mm)."""
    measured = trace("RD_2D_0.3m_6.8s_720deg")
    prediction = replay(model, measured, 0.0, stokes)
    window = prediction.motion_window
    base = align(prediction.t, prediction.height, measured.height_t, measured.height, *window)
    delta = 0.4137
    moved = align(
        prediction.t, prediction.height, measured.height_t + delta, measured.height, *window
    )
    assert moved.shift - base.shift == pytest.approx(delta, abs=1e-6)

    rng = np.random.default_rng(0)
    true_shift = 12.3456
    t_video = np.arange(0.0, 30.0, 1 / 60)
    clean = np.interp(t_video - true_shift, prediction.t, prediction.height, left=0.0)
    found = align(prediction.t, prediction.height, t_video, clean, *window)
    assert found.shift == pytest.approx(true_shift, abs=1e-5)
    noisy = clean + 5e-4 * rng.standard_normal(t_video.size)
    found = align(prediction.t, prediction.height, t_video, noisy, *window)
    assert found.shift == pytest.approx(true_shift, abs=1 / 60)
    assert found.correlation > 0.99


def test_decay_fit_recovers_frequency_and_damping():
    """A damped 3.0 Hz wave with a second harmonic and noise, sampled at 60 Hz: f and ζ come back."""
    rng = np.random.default_rng(1)
    t = np.arange(0, 10, 1 / 60)
    w, zeta = 2 * np.pi * 3.0, 0.01
    wd = w * np.sqrt(1 - zeta**2)
    h = 4e-3 * np.exp(-zeta * w * t) * np.cos(wd * t + 0.3)
    h += 1e-3 * np.exp(-2 * zeta * w * t) * np.cos(2 * wd * t) + 3e-4 * rng.standard_normal(t.size)
    fit = fit_decay(t, h, 2 * np.pi * 3.05)
    assert fit.omega_d == pytest.approx(wd, rel=1e-3)
    assert fit.zeta == pytest.approx(zeta, rel=0.1)
    assert fit.amplitude == pytest.approx(4e-3, rel=0.05)


def test_stokes_damping_against_closed_forms():
    """Deep fill: the boundary-layer quadrature reduces to ζ = ½√(ν/2ω)(ξ²+1)/((ξ²−1)R) (wall layer
    only, Case & Parkinson / Miles), and at the experiment's fill it lies below the empirical
    Mikishev-Dorozhkin value (clean-surface theory omits contact-line and surface-film losses)."""
    nu, xi = 1.0e-6, 1.8411837813406593
    omega = cylinder_frequencies(R, 20 * R, 1)[0]
    deep = 0.5 * np.sqrt(nu / (2 * omega)) * (xi**2 + 1) / ((xi**2 - 1) * R)
    assert stokes_damping(R, 20 * R, 1)[0] == pytest.approx(deep, rel=1e-6)
    ratio = stokes_damping(R, H, 1)[0] / mikishev_dorozhkin_damping(R, H)
    assert 0.5 < ratio < 0.9


def test_malformed_trace_is_one_sentence_with_file_and_line(tmp_path, capsys):
    """A bad number on line 57: one sentence naming the file and the line; the CLI exits 2, no output."""
    good = TRACES / "TRD_3D_0.3m_3s_270deg_trajectory.csv"
    lines = good.read_text().splitlines()
    lines[56] = lines[56].replace(",0,", ",zero,", 1)
    bad = tmp_path / "broken_trajectory.csv"
    bad.write_text("\n".join(lines) + "\n")
    with pytest.raises(InputError) as info:
        load_trace(bad)
    message = str(info.value)
    assert str(bad) in message and "line 57" in message
    assert message.count(". ") == 0 and message.endswith(".") and "\n" not in message

    short = tmp_path / "short_height.csv"
    short.write_text("t_s,height_mm\n0.0,0.0\n0.0167,1.0,2.0\n")
    out, png = tmp_path / "out.json", tmp_path / "out.png"
    status = main(
        ["replay", str(good), "--height", str(short), "--json", str(out), "--plot", str(png)]
    )
    err = capsys.readouterr().err.strip().splitlines()
    assert status == 2 and len(err) == 1
    assert str(short) in err[0] and "line 3" in err[0]
    assert not out.exists() and not png.exists() and list(tmp_path.glob("*.part*")) == []


def test_a_shift_longer_than_the_recording_exits_3(tmp_path, capsys):
    """The trajectory's clock 100 s late against a 21 s recording: the fitted shift (about -93 s)
    cannot be a real alignment, so the command says so and exits 3 (issue 16), keeping its JSON."""
    stem = "TRD_3D_0.3m_3s_270deg"
    rows = (TRACES / f"{stem}_trajectory.csv").read_text().splitlines()
    late = [rows[0]] + [
        f"{float(r.split(',', 1)[0]) + 100:.3f},{r.split(',', 1)[1]}" for r in rows[1:]
    ]
    trajectory = tmp_path / f"{stem}_trajectory.csv"
    trajectory.write_text("\n".join(late) + "\n")
    out = tmp_path / "late.json"
    height = TRACES / f"{stem}_height.csv"
    status = main(["replay", str(trajectory), "--height", str(height), "--json", str(out)])
    err = capsys.readouterr().err
    assert status == 3
    assert "is longer than the 20.7 s recording" in err and "exit status 3" in err
    (record,) = json.loads(out.read_text())["traces"]
    assert record["shift"] == pytest.approx(7.03 - 100, abs=0.05)  # the shipped trace's 7.03 s


def test_batch_over_the_shipped_folder(tmp_path, model):
    """Batch mode over the shipped folder: JSON with every trace and its sensitivity, the table and
    the plots; the identified preset and the closed form predict peaks within 10 % of each other."""
    out, table, plots = tmp_path / "replay.json", tmp_path / "table.md", tmp_path / "plots"
    status = main(
        ["replay", str(TRACES), "--json", str(out), "--table", str(table), "--plot", str(plots)]
    )
    assert status == 0
    document = json.loads(out.read_text())
    assert assert_units_declared(out)["peak_measured_mm"] == "mm"
    assert document["model"]["source"] == "identified"
    assert len(document["traces"]) == 6 and len(document["summary"]) == 6
    for record in document["traces"]:
        analytic = record["sensitivity"]["analytic model"]["peak_predicted_mm"]
        assert analytic == pytest.approx(record["peak_predicted_mm"], rel=0.1)
        assert record["shift"] is not None
    assert "| TRD |" in table.read_text()
    assert len(list(plots.glob("*.png"))) == 7
    # The Python API gives the command's record of a trace (one source), and its figures.
    stem = "RD_2D_0.3m_6.8s_720deg"
    one = st.replay(TRACES / f"{stem}_trajectory.csv", TRACES / f"{stem}_height.csv")
    (written,) = [r for r in document["traces"] if r["stem"] == stem]
    assert one.to_record()["traces"] == [written] and one.to_record()["model"] == document["model"]
    assert one.table().count("\n") == 2 and "| RD | 1 |" in one.table()
    replayed = one.traces[0]
    figure = trace_figure(replayed.trace, replayed.prediction, replayed.comparison)
    assert_titled_and_labelled(figure, f"{stem}: peak predicted 21.4 mm, measured 22.1 mm")
    summary = summary_figure([replayed.comparison], one.summary)
    assert_titled_and_labelled(summary, "Replay of 1 measured trace:")


def test_closed_form_model_matches_identified_frequencies(model):
    """The FE-identified preset's first mode equals the closed form to 1e-4 (same cylinder)."""
    analytic = cylinder_model(R, H, 3)
    assert model.natural_frequencies[0] == pytest.approx(analytic.natural_frequencies[0], rel=1e-4)


def synthetic_trace(acceleration_xy, roll, pitch, yaw, duration=12.0, dt=2e-3):
    """A commanded motion built in code: smooth horizontal acceleration profile (2,) [m/s²] times a
    0→1→0 bump over 6 s, with roll/pitch/yaw [rad] given as functions of that bump."""
    t = np.arange(0.0, duration, dt)
    tau = np.clip((t - 1.0) / 6.0, 0.0, 1.0)
    bump = np.sin(np.pi * tau) ** 4  # smooth, slow against the 0.33 s slosh period
    acc = bump[:, None] * np.asarray(acceleration_xy)[None, :]
    vel = np.cumsum(acc, axis=0) * dt
    pos = np.cumsum(vel, axis=0) * dt
    position = np.column_stack([pos, np.zeros_like(t)])
    rotation = Rotation.from_euler("xyz", np.column_stack([roll(bump), pitch(bump), yaw(tau)]))
    return MeasuredTrace("synthetic", t, position, rotation.as_quat())


@pytest.fixture(scope="module")
def closed_form():
    return cylinder_model(R, H, 3)


def test_quasi_static_motions_give_the_level_surface(closed_form):
    """Slow motions (independent of the model's dynamics): the surface stays level in the world.

    - A slow horizontal acceleration a along a diagonal: the wall height is R |a|/g (2-D pendulums
      give the same answer in every direction).
    - The same acceleration with the container tilted so that its axis follows the specific force
      (a waiter's tray, roll ψ = −atan(a_y/g), pitch φ = atan(a_x/g)): the liquid is at rest in the
      container, height ≈ 0. This fixes the signs of tilt against translation in x and in y.
    - A slow tilt alone of 20° about x: the level surface seen from the container, R tan 20°.
    - A yaw of 900° about the axis: nothing (an inviscid liquid does not follow it).
    """
    g, a = closed_form.g, np.array([0.6, -0.8])
    zero = lambda s: 0.0 * s  # noqa: E731
    tilted = synthetic_trace(
        a,
        roll=lambda s: -np.arctan(a[1] * s / g),
        pitch=lambda s: np.arctan(a[0] * s / g),
        yaw=zero,
    )
    cases = {
        "translation": (synthetic_trace(a, zero, zero, zero), R * np.linalg.norm(a) / g),
        "tray": (tilted, 0.0),
        "tilt": (
            synthetic_trace([0.0, 0.0], lambda s: np.radians(20) * s, zero, zero),
            R * np.tan(np.radians(20)),
        ),
        "yaw": (synthetic_trace([0.0, 0.0], zero, zero, lambda s: np.radians(900) * s), 0.0),
    }
    for name, (motion, expected) in cases.items():
        prediction = replay(closed_form, motion, 0.0, [0.05, 0.05, 0.05], hold=0.0)
        mid = np.argmin(np.abs(prediction.t - 4.0))  # the bump's top: quasi-static
        assert prediction.height[mid] == pytest.approx(expected, abs=0.03 * R * 0.1), name


def test_damping_ratios_given_as_numbers_or_as_text_are_the_same_and_checked_alike():
    """--damping as text and the API's numbers reach the replay as the same ζ_i, to the bit (a
    ratio with 17 digits included); either is refused in one sentence when a count or a range is
    wrong."""
    from sloshtray.sim.replay.run import damping_ratios, make_setup

    analytic = cylinder_model(R, H, 3)
    ratios = (0.1 / 3, 2e-3, 0.0)
    text = ",".join(repr(z) for z in ratios)
    for given in (ratios, text, np.array(ratios)):
        setup = make_setup(analytic, "analytic", damping=given)
        assert damping_ratios(setup, None).tolist() == list(ratios)
    for bad in ((0.01, 0.02), (0.01, 0.02, 1.0), (0.01, float("nan"), 0.0), "0.01,0.02", "1_0,0,0"):
        with pytest.raises(InputError, match="must hold 3 ratios in"):
            make_setup(analytic, "analytic", damping=bad)
