"""``plan --fastest`` with the UR3e's limits: joint speeds (IK) and torques (inverse dynamics).

References: UR3E.md's independent UR3e check model measured, for a similar setup (Martini glass,
0.45 m sideways 0.30 m in front of the base, glass 0.12 m below a downward flange), shortest
speed-feasible durations of about 1.0 s for the tray and 1.4 s upright: the virtual pivot moves less
than the glass. The torques are checked against MuJoCo's forward physics of the same move.
"""

import json

import numpy as np
import pytest
from units_check import assert_units_declared

from sloshtray.control.planner import fastest_duration, plan_maneuver
from sloshtray.identification.analytic import cylinder_model
from sloshtray.identification.geometry.container import load_container
from sloshtray.identification.model_json import write_model
from sloshtray.identification.model_source import load_model
from sloshtray.sim import cli
from sloshtray.sim.episode.feedforward import inverse_dynamics
from sloshtray.sim.episode.glass_part import GlassOptions
from sloshtray.sim.episode.run import EpisodeOptions, run_episode
from sloshtray.sim.robot.feasibility import CONTROL_RATE, RobotFeasibility
from sloshtray.sim.robot.workspace import TaskPlacement

DISTANCE = 0.45


@pytest.fixture(scope="module")
def martini():
    return load_model("martini"), load_container("martini")


@pytest.fixture(scope="module")
def robot(martini):
    model, container = martini
    return RobotFeasibility(model, container.rim_profile())


def _plan(model, method, duration, hold=0.0):
    return plan_maneuver(
        model, method=method, duration=duration, sample_rate=CONTROL_RATE, hold=hold
    )


@pytest.fixture(scope="module")
def fastest(martini, robot):
    """The robot-bound fastest duration of each method (no pitch or acceleration limit)."""
    model, _ = martini
    return {
        method: fastest_duration(
            model, DISTANCE, method=method, feasible=robot, sample_rate=CONTROL_RATE
        )
        for method in ("tray", "upright")
    }


def test_tray_is_faster_than_upright_on_the_robot(fastest):
    # Measured 1.077 s and 1.433 s; UR3E.md's independent check model: ~1.0 s and ~1.4 s. The bands
    # allow the two UR3e models' differences (link inertias, mount) of ±15 %.
    assert 0.9 < fastest["tray"] < 1.2
    assert 1.25 < fastest["upright"] < 1.6
    assert fastest["tray"] < 0.85 * fastest["upright"]  # measured ratio 0.75 (reference 0.71)


@pytest.mark.parametrize("method", ["tray", "upright"])
def test_the_fastest_duration_is_feasible_and_five_percent_less_is_not(
    martini, robot, fastest, method
):
    model, _ = martini
    duration = fastest[method]
    assert robot(_plan(model, method, duration))
    uses = robot.limit_uses(_plan(model, method, duration))
    bound = max(uses, key=lambda use: use.ratio)
    # The bisection stops within 1 ms, so the binding limit is used to within a fraction of a percent.
    assert bound.ratio == pytest.approx(1.0, abs=0.01)
    assert not robot(_plan(model, method, 0.95 * duration))
    assert "_joint" in robot.reason and "limit" in robot.reason and "t = " in robot.reason


def test_the_episode_runs_the_fastest_tray_within_the_limits(martini, robot, fastest):
    model, container = martini
    plan = _plan(model, "tray", fastest["tray"], hold=None)
    servo_peaks = []
    for physics_rate in (2000.0, 4000.0):
        result = run_episode(
            model,
            plan,
            container.rim_profile(),
            placement=TaskPlacement.from_options(None, None, DISTANCE),
            options=EpisodeOptions(physics_rate=physics_rate, pose_rate=0.0),
        )
        assert result.record["max_joint_speed_ratio"] <= 1.0 + 1e-9
        assert result.record["max_torque_ratio"] < 1.0
        servo_peaks.append(result.record["max_torque_ratio"])
    # Independent check of the inverse dynamics: the peak joint torque of MuJoCo's forward physics
    # (servo force plus the actuators' gravity compensation) converges to first order in the step
    # (implicit servo damping); its Richardson limit is the inverse-dynamics torque.
    torques, _ = inverse_dynamics(result.scene, result.joint_trajectory, plan.trajectory)
    predicted = (np.abs(torques).max(axis=0) / robot.load(plan).torque_limits).max()
    assert 2 * servo_peaks[1] - servo_peaks[0] == pytest.approx(predicted, rel=0.02)


def test_a_payload_beyond_the_torque_limits_is_refused_naming_the_joint(martini):
    model, container = martini
    heavy = RobotFeasibility(model, container.rim_profile(), glass=GlassOptions(bracket_mass=8.0))
    assert not heavy(_plan(model, "tray", 1.6))
    assert "torque limit" in heavy.reason and "elbow_joint" in heavy.reason


def test_plan_fastest_prints_the_bounding_joint(tmp_path, capsys, fastest):
    summary = tmp_path / "plan.json"
    argv = ["plan", "martini", "--fastest", "--method", "upright", "--json", str(summary)]
    slosh = ["--max-pitch", "1.5", "--max-residual", "1000"]  # upright: else its slosh binds
    assert cli.main([*argv, *slosh]) == 0
    out = capsys.readouterr().out
    assert "fastest upright       bounded by speed of shoulder_pan_joint" in out
    assert "(1.000 of its limit 3.142)" in out
    record = json.loads(summary.read_text())
    assert record["duration"] == pytest.approx(fastest["upright"], abs=2e-3)
    assert record["fastest_bound"]["name"] == "speed of shoulder_pan_joint"
    assert assert_units_declared(summary)["value"]["speed of *"] == "rad/s"


def test_no_robot_limits_keeps_the_plan_only_fastest(martini, tmp_path, capsys, fastest):
    model, _ = martini
    summary = tmp_path / "plan.json"
    argv = ["plan", "martini", "--fastest", "--method", "upright", "--json", str(summary)]
    slosh = ["--max-pitch", "1.5", "--max-residual", "1000"]  # upright's pitch is 0: its slosh only
    assert cli.main([*argv, "--no-robot-limits", *slosh]) == 0
    assert "bounded by acceleration" in capsys.readouterr().out
    record = json.loads(summary.read_text())
    plan_only = fastest_duration(
        model, DISTANCE, method="upright", max_pitch=0.35, max_acceleration=5.0
    )
    assert record["duration"] == plan_only < fastest["upright"]
    # within the default limits upright's fastest is 2.69 s, bounded by 0.05 mm of residual
    # elevation (at 1.09 s: 39 mm, and pendulum 1 swings to 1.23 rad, beyond the linear model)
    assert cli.main([*argv, "--no-robot-limits"]) == 0
    assert "bounded by residual elevation" in capsys.readouterr().out
    record = json.loads(summary.read_text())
    assert record["residual_elevation_mm"] <= 0.05 and record["duration"] > 2 * plan_only


def test_a_model_without_its_glass_needs_no_robot_limits(tmp_path, capsys):
    model_file = tmp_path / "cylinder.json"
    write_model(cylinder_model(0.04, 0.05, 3), model_file)
    assert cli.main(["plan", str(model_file), "--fastest"]) == 2
    error = capsys.readouterr().err.strip()
    assert "container.source" in error and "--no-robot-limits" in error and "\n" not in error
