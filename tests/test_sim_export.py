"""The exported joint trajectory: read back, it drives MuJoCo to the episode's slosh and joint paths.

Round trip on the UR3e (a short tray move, 0.2 m in 1 s, the default hold): the CSV and the ROS 2 JSON read back
give the episode's joint samples to 1e-9 rad, and MuJoCo driven by the file's samples (no IK) leaves the
episode's residual slosh within 1 %. Independent checks of the file itself: it starts and ends at
rest, its approach from home starts at the robot's home, its velocities are the derivative of its
positions, and its speeds stay within the stated margin of the arm's limits.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from units_check import assert_units_declared

from sloshtray.control.planner import plan_maneuver
from sloshtray.errors import InputError
from sloshtray.identification.geometry.container import load_container
from sloshtray.identification.model_source import load_model
from sloshtray.sim.episode.run import EpisodeOptions, run_episode
from sloshtray.sim.robot.description import load_robot
from sloshtray.sim.robot.joint_export import (
    SPEED_MARGIN,
    build_export,
    episode_samples,
    read_export,
    urscript_text,
    write_export,
)

UR3E = load_robot("ur3e")


@pytest.fixture(scope="module")
def episode_and_plan():
    model, container = load_model("martini"), load_container("martini")
    plan = plan_maneuver(model, method="tray", distance=0.2, duration=1.0)  # short, default hold
    options = EpisodeOptions(pose_rate=0.0)
    result = run_episode(model, plan, container.rim_profile(), options=options)
    return model, container, plan, options, result


def test_round_trip_reproduces_joints_and_slosh(episode_and_plan, tmp_path: Path) -> None:
    model, container, plan, options, result = episode_and_plan
    joints = result.joint_trajectory
    export = build_export(UR3E, joints.t, joints.q, joints.qd, {"model": "martini"})
    limits = {}
    for suffix in (".csv", ".json"):
        limits = write_export(tmp_path / f"move{suffix}", export, UR3E)
        back = read_export(tmp_path / f"move{suffix}")
        assert_units_declared(tmp_path / f"move{suffix}")
        t, q, qd = episode_samples(back)
        assert np.abs(q - joints.q).max() < 1e-9 and np.abs(qd - joints.qd).max() < 1e-9
        np.testing.assert_allclose(t, joints.t, atol=1e-9)
    assert limits["peak_speed_ratio"] <= SPEED_MARGIN
    # The file itself: home first, rest at both ends, velocities = derivative of positions.
    np.testing.assert_allclose(back.q[0], UR3E.home, atol=1e-12)
    assert np.abs(back.qd[[0, -1]]).max() < 1e-3
    mid = np.gradient(back.q, back.sample_period, axis=0)[1:-1]
    assert np.abs(mid - back.qd[1:-1]).max() < 0.05 * np.abs(back.qd).max()
    replayed = run_episode(
        model,
        plan,
        container.rim_profile(),
        options=options,
        joints=(t, q, qd),
    )
    expected = result.record["residual_elevation_mm"]
    assert replayed.record["residual_elevation_mm"] == pytest.approx(expected, rel=0.01)
    script = urscript_text(export)
    assert script.count("  servoj(") == export.t.size and "0.002, 0.1, 300)" in script


def test_too_fast_a_file_is_refused_before_writing(episode_and_plan, tmp_path: Path) -> None:
    joints = episode_and_plan[4].joint_trajectory
    fast = build_export(UR3E, joints.t / 3, joints.q, 3 * joints.qd, {})
    with pytest.raises(InputError, match=r"of the UR3e's speed limit, beyond the export margin"):
        write_export(tmp_path / "fast.csv", fast, UR3E)
    assert not list(tmp_path.iterdir())
