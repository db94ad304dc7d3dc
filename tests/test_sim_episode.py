"""MuJoCo episodes on the Martini glass: residual slosh, the embedding check, refusals.

What users asked for (issue 5), on the paper's maneuver (0.45 m in 1.6 s, L_P = 0.234 m, m_T = 0.3 kg):
the virtual tray leaves a residual elevation below 0.5 mm and below a tenth of the upright move's;
φ_1 stays below 1e-2 of its upright peak during the move; and the linear pendulum model, driven by the
container motion MuJoCo actually produced, reproduces MuJoCo's pendulum angles within 5 % RMS.
The references are independent of the MuJoCo model: the identified liquid's geometry (ρV and centre
of mass from the container profile) and the linear model (8c) of the control part.
"""

from __future__ import annotations

import numpy as np
import pytest
from dm_control import mjcf

from sloshtray.control.planner import plan_maneuver
from sloshtray.errors import InputError
from sloshtray.identification.geometry.container import load_container
from sloshtray.identification.model_source import load_model
from sloshtray.sim.cli import main
from sloshtray.sim.episode.glass_part import build_glass_part
from sloshtray.sim.episode.run import EpisodeOptions, run_episode, steps_per_sample
from sloshtray.sim.episode.scene import build_scene
from sloshtray.sim.robot.workspace import default_placement


@pytest.fixture(scope="module")
def martini():
    return load_model("martini"), load_container("martini")


def episode(martini, method: str, duration: float = 1.6):
    model, container = martini
    plan = plan_maneuver(model, method=method, duration=duration)
    return run_episode(
        model,
        plan,
        container.rim_profile(),
        placement=default_placement(),
        options=EpisodeOptions(pose_rate=0.0),
    )


@pytest.fixture(scope="module")
def tray_run(martini):
    return episode(martini, "tray")


@pytest.fixture(scope="module")
def upright_run(martini):
    return episode(martini, "upright")


@pytest.fixture(scope="module")
def tray(tray_run):
    return tray_run.record


@pytest.fixture(scope="module")
def upright(upright_run):
    return upright_run.record


def test_tray_leaves_residual_below_half_a_millimetre_and_a_tenth_of_upright(tray, upright):
    assert tray["residual_elevation_mm"] < 0.5
    assert tray["residual_elevation_mm"] < 0.05  # every bundled arm's bound (test_sim_arms.py)
    assert tray["residual_elevation_mm"] < 0.1 * upright["residual_elevation_mm"]


def test_first_mode_stays_below_a_hundredth_of_upright_during_the_tray_move(tray, upright):
    assert tray["peak_rad"][0] < 1e-2 * upright["peak_rad"][0]


@pytest.mark.parametrize("which", ["tray", "upright"])
def test_linear_model_driven_by_mujoco_motion_reproduces_the_angles(which, request):
    record = request.getfixturevalue(which)
    assert record["embedding_rms"] < 0.05


def test_tracking_and_speed_are_reported_within_limits(tray, upright):
    for record in (tray, upright):
        assert 0 < record["max_joint_speed_ratio"] < 1
        # With the model-based feed-forward the servos track to the UR3e's repeatability (±0.03 mm).
        assert record["max_tracking_error_mm"] < 0.1
        assert record["max_orientation_error_mrad"] < 0.5
        assert record["sim_seconds"] > 1.6 + 3 * 0.3  # the hold covers three first-mode periods
    assert tray["max_pitch"] > 0.1 > upright["max_pitch"]


def test_liquid_reaction_is_the_liquids_inertia_and_weight(martini, upright_run):
    """The force on the container pushes against the acceleration and carries the weight."""
    model, container = martini
    traces = upright_run.traces
    weight = container.liquid_mass * model.g
    horizontal = traces.liquid_force @ traces.direction
    acceleration = traces.specific_force(model.g)
    # Quasi-static share: the liquid pushes back against the acceleration (H_xx → +m ω², (9a)).
    assert np.corrcoef(horizontal, acceleration)[0, 1] < -0.8
    np.testing.assert_allclose(traces.liquid_force[0], [0, 0, -weight], atol=1e-3 * weight)
    # At rest the weight acts on the glass axis, under the flange: a lever below 1 mm (the sag tilts
    # the axis by about 1 mrad).
    assert np.linalg.norm(traces.liquid_torque[0]) < weight * 1e-3


def test_martini_glass_part_weighs_and_balances_as_the_liquid(martini):
    model, container = martini
    part = build_glass_part(model, container.rim_profile())
    scene = build_scene(part, 1000.0)
    physics = scene.physics
    liquid = physics.bind(part.liquid)
    assert liquid.subtreemass == pytest.approx(container.liquid_mass, rel=1e-9)
    origin = physics.bind(part.container_frame)
    com = origin.xmat.reshape(3, 3).T @ (liquid.subtree_com - origin.xpos)
    assert com[2] == pytest.approx(-model.centre_of_mass_depth, abs=1e-12)
    assert com[2] == pytest.approx(-container.centre_of_mass_depth, rel=1e-2)
    np.testing.assert_allclose(com[:2], 0.0, atol=1e-12)


def test_pendulum_hinges_keep_their_own_settings_in_the_composed_scene(martini):
    """The robot's default classes (armature 0.1 on its joints) must not reach the pendulum hinges."""
    model, container = martini
    part = build_glass_part(model, container.rim_profile())
    physics = build_scene(part, 1000.0).physics
    hinges = physics.bind(part.hinges_y + part.hinges_x)
    np.testing.assert_array_equal(hinges.armature, 0.0)
    np.testing.assert_array_equal(hinges.frictionloss, 0.0)
    assert isinstance(physics, mjcf.Physics)


def test_a_plan_beyond_the_speed_limit_is_refused_naming_joint_and_time(martini):
    with pytest.raises(InputError, match=r"_joint .* t = \d"):
        episode(martini, "upright", duration=0.8)


def test_physics_rate_must_be_a_whole_multiple_of_the_control_rate():
    assert steps_per_sample(0.002, 1000.0) == 2
    assert steps_per_sample(1.6 / 801, 1000.0) == 2  # the planner's grid, rounded to end the move
    with pytest.raises(InputError, match="--physics-rate 750"):
        steps_per_sample(0.002, 750.0)


@pytest.mark.parametrize(
    ("option", "named"),
    [
        (["--damping", "0.1"], "--damping"),
        (["--damping=nan,0,0"], "--damping"),
        (["--physics-rate", "750"], "--physics-rate"),
        (["--physics-rate", "nan"], "--physics-rate"),
        (["--hold", "0"], "--hold 0 s is shorter than the 3 first-mode periods"),
    ],
)
def test_the_command_refuses_bad_input_with_status_2_and_no_files(tmp_path, capsys, option, named):
    rrd, record = tmp_path / "out.rrd", tmp_path / "out.json"
    status = main(["episode", "martini", *option, "--rrd", str(rrd), "--json", str(record)])
    assert status == 2
    assert named in capsys.readouterr().err
    assert not list(tmp_path.iterdir())


def test_a_model_without_elevation_output_is_refused_before_the_episode(tmp_path, capsys):
    import dataclasses

    from sloshtray.identification.analytic import cylinder_model
    from sloshtray.identification.model_json import write_model

    write_model(
        dataclasses.replace(cylinder_model(0.04, 0.05), elevation=None), tmp_path / "m.json"
    )
    assert main(["episode", str(tmp_path / "m.json"), "--json", str(tmp_path / "r.json")]) == 2
    assert "'elevation_output'" in capsys.readouterr().err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["m.json"]
