"""The validation: pendulum reactions (8a)-(8b) against their closed forms, FE against pendulums, the CLI.

References: the closed-form transfer functions (9)-(11); the analytic cylinder pendulum model of the
literature against the cylinder's FE transient; and on the Martini glass the paper's observations
(Sect. 5.4): forces and torques agree, the tray move keeps the FE elevation below 0.5 mm, and the
upright move leaves far more residual slosh than the tray move.
"""

import json

import numpy as np
import pytest
from harmonic_ramp import ramped_sine, steady_amplitude
from units_check import assert_units_declared

from sloshtray.control.pendulum_reactions import pendulum_reactions, static_torque_coefficient
from sloshtray.control.planner import plan_maneuver
from sloshtray.control.validation.fe_check import validate_plan
from sloshtray.identification.analytic import cylinder_model
from sloshtray.identification.fe.model import build_fe_model
from sloshtray.identification.geometry.container import load_container
from sloshtray.identification.model_json import model_to_dict
from sloshtray.identification.model_source import load_model
from sloshtray.sim.cli import main

PIVOT = 0.234
TEST_MESH_SIZE = 0.008  # [m] a coarse P2 mesh (~200-300 DOFs) keeps the tests fast


@pytest.fixture(scope="module")
def analytic_cylinder():
    """The literature's 3-pendulum model of the cylinder preset (R 40 mm, h 50 mm)."""
    return cylinder_model(0.04, 0.05, 3, frozen_inertia=1e-5)


@pytest.mark.parametrize("load_case", ["sway", "pitch"])
def test_pendulum_reactions_reproduce_the_transfer_functions(analytic_cylinder, load_case):
    """Ramped harmonic sway or pitch: F_x and the dynamic M_y oscillate with (9)-(11)."""
    model = analytic_cylinder
    omega = 0.5 * sum(model.natural_frequencies[:2])
    period = 2 * np.pi / omega
    t = np.linspace(0.0, 30 * period, 30 * 800 + 1)  # the linear hold errs by ~(ωh)²/12
    motion, acceleration = ramped_sine(t, omega, ramp=15 * period)
    zero = np.zeros_like(t)
    if load_case == "sway":
        reactions = pendulum_reactions(model, t, acceleration, zero, zero, PIVOT)
    else:
        reactions = pendulum_reactions(model, t, zero, motion, acceleration, PIVOT)
    H_xx, H_xphi, H_phiphi = model.transfer_functions([omega], PIVOT)
    expected = (H_xx[0], H_xphi[0]) if load_case == "sway" else (H_xphi[0], H_phiphi[0])
    start = t[-1] - 10 * period
    for signal, H in zip((reactions.force_x, reactions.torque_y), expected, strict=True):
        in_phase, quadrature = steady_amplitude(
            t, signal, omega, start, free=tuple(model.natural_frequencies)
        )
        assert in_phase == pytest.approx(H, rel=1e-4)
        assert abs(quadrature) < 1e-4 * abs(H)


def test_static_torque_is_the_low_frequency_pitch_stiffness(analytic_cylinder):
    """The removed static part is M_y/φ of a steady tilt, eq. (10b) at ω = 0."""
    model = analytic_cylinder
    m0, m, g = model.frozen.m, model.masses, model.g
    bar0, bar = model.lever_arms(PIVOT)
    expected = -g * (m0 * bar0 + m @ bar) + g * m @ model.lengths
    assert static_torque_coefficient(model, PIVOT) == pytest.approx(expected, rel=1e-12)


def test_fe_transient_matches_the_analytic_cylinder_pendulums(analytic_cylinder):
    """Independent models of one cylinder: FE (this mesh) and the literature's pendulums."""
    fe_model = build_fe_model(load_container("cylinder"), "axisymmetric", mesh_size=TEST_MESH_SIZE)
    for method in ("tray", "upright"):
        plan = plan_maneuver(analytic_cylinder, method=method)
        metrics = validate_plan(analytic_cylinder, fe_model, plan).metrics
        assert metrics.force_nrmse < 2e-3
        assert metrics.torque_nrmse < 2e-2  # I_0 is a free choice of the analytic model
        assert metrics.peak_elevation_mm == pytest.approx(
            metrics.pendulum_peak_elevation_mm, rel=0.1
        )


@pytest.fixture(scope="module")
def martini():
    """The identified Martini model, its axisymmetric FE model and the tray and upright runs."""
    model = load_model("martini")
    fe_model = build_fe_model(load_container("martini"), "axisymmetric", mesh_size=TEST_MESH_SIZE)
    return {
        method: validate_plan(model, fe_model, plan_maneuver(model, method=method))
        for method in ("tray", "upright")
    }


def test_martini_tray_move_fe_and_pendulums_agree(martini):
    metrics = martini["tray"].metrics
    assert metrics.force_nrmse < 0.05
    assert metrics.torque_nrmse < 0.10
    assert metrics.peak_elevation_mm < 0.5  # the paper's observation (Fig. 9)


def test_martini_upright_move_leaves_far_more_residual_slosh(martini):
    tray, upright = martini["tray"].metrics, martini["upright"].metrics
    assert upright.residual_elevation_mm > 20 * tray.residual_elevation_mm
    assert upright.residual_elevation_mm == pytest.approx(
        upright.pendulum_residual_elevation_mm, rel=0.1
    )


def test_the_validation_figures_are_titled_and_every_line_labelled(martini):
    from figure_checks import assert_titled_and_labelled

    from sloshtray.control.validation.plot import snapshot_figure, validation_figure

    tray = martini["tray"]
    fig = validation_figure(tray.fe, tray.pendulum, tray.plan.duration, "martini: tray")
    assert_titled_and_labelled(fig, "FE model against the pendulum model: martini: tray")
    points = len(tray.fe.points)
    assert len(fig.axes[2].get_lines()) == 2 * points + 1  # FE and pendulum per point, the end
    fig = snapshot_figure(tray.fe, "martini: tray")
    assert_titled_and_labelled(fig, "Free-surface elevation of the FE model: martini: tray")
    assert [ax.get_title() for ax in fig.axes[:2]] == [
        "t = 0.32 s",
        "t = 0.64 s",
    ]  # 1/5, 2/5 of 1.6 s


def test_validate_command_writes_json_plot_and_snapshots(tmp_path, analytic_cylinder):
    record = model_to_dict(analytic_cylinder)
    record["container"]["source"] = "cylinder"
    model_file = tmp_path / "cylinder.json"
    model_file.write_text(json.dumps(record))
    out = {name: tmp_path / name for name in ("v.json", "v.png", "s.png")}
    argv = [
        "validate",
        str(model_file),
        "--duration",
        "1.2",
        "--mesh-size",
        "0.008",
        "--json",
        str(out["v.json"]),
    ]
    argv += ["--plot", str(out["v.png"]), "--snapshots", str(out["s.png"])]
    assert main(argv) == 0
    metrics = json.loads(out["v.json"].read_text())
    assert assert_units_declared(out["v.json"])["max_torque_nm"] == "N m"
    assert metrics["duration"] == 1.2 and metrics["method"] == "tray"
    assert metrics["force_nrmse"] < 2e-3
    for key in ("torque_nrmse", "peak_elevation_mm", "residual_elevation_mm"):
        assert np.isfinite(metrics[key])
    assert out["v.png"].stat().st_size > 10_000 and out["s.png"].stat().st_size > 10_000


def test_validate_command_refuses_a_model_without_its_container(
    tmp_path, analytic_cylinder, capsys
):
    model_file = tmp_path / "orphan.json"
    model_file.write_text(json.dumps(model_to_dict(analytic_cylinder)))
    out = tmp_path / "v.json"
    assert main(["validate", str(model_file), "--json", str(out)]) == 2
    assert "container.source" in capsys.readouterr().err
    assert not out.exists()


def test_validate_command_refuses_a_bad_alpha(tmp_path, analytic_cylinder, capsys):
    record = model_to_dict(analytic_cylinder)
    record["container"]["source"] = "cylinder"
    model_file = tmp_path / "cylinder.json"
    model_file.write_text(json.dumps(record))
    assert main(["validate", str(model_file), "--alpha", "0.2"]) == 2
    assert "alpha" in capsys.readouterr().err
