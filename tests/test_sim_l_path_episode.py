"""``sloshtray episode martini --task l-path``: the L path's bend in MuJoCo, with the tray designed for the
time-varying axial specific force (control/task/varying_gravity.py), integrated with RK4 (the task
episode's integrator, sim/episode/run.py TASK_INTEGRATOR).

References: the constant-g design's own linear check (mode 2 keeps 7.8e-3 rad there, which MuJoCo
reproduced, 6.8e-3) and the container upright along the same path and time law (linear check: MuJoCo
refuses that plan, shoulder_pan beyond its speed limit). The issue's bars: residual below 0.05 mm and
1/20 of upright, peak below 0.5 mm (measured 0.0225 mm = 1/33, 0.257 mm; with ``implicitfast``, the
straight line's integrator, 0.068 mm: tests/benchmarks/bench_l_path.py).
"""

from __future__ import annotations

import json

import numpy as np
import pytest

from sloshtray.control.task.spatial_plan import plan_task
from sloshtray.control.task.task import load_task
from sloshtray.identification.geometry.container import load_container
from sloshtray.identification.model_source import load_model
from sloshtray.sim.cli import main
from sloshtray.sim.episode.run import EpisodeOptions, run_episode


def test_the_l_path_in_mujoco_meets_the_bars_and_keeps_little_of_mode_2(tmp_path):
    record_path = tmp_path / "l.json"
    assert main(["episode", "martini", "--task", "l-path", "--json", str(record_path)]) == 0
    record = json.loads(record_path.read_text())
    model, task = load_model("martini"), load_task("l-path")
    constant_g = plan_task(model, task, varying_g=False).summary
    upright = plan_task(model, task, method="upright").summary
    assert record["residual_rad"][1] < 0.2 * constant_g["residual_rad"][1]
    assert record["residual_elevation_mm"] < 0.05
    assert record["residual_elevation_mm"] < upright["residual_elevation_mm"] / 20
    assert record["peak_elevation_mm"] < 0.5
    assert record["max_deviation_mm"] <= 20.0
    assert 0 < max(record["via_deviation_mm"]) <= 20.0  # reported (11.2 mm)
    assert record["max_tracking_error_mm"] < 0.01  # the reference at mid-step (rollout.py)


def test_the_task_episode_is_converged_in_the_physics_step():
    # RK4 (the task's integrator) gives the same residual at 1 and 2 kHz; implicitfast's O(h) error
    # (Coriolis and centripetal forces at the step's start velocity) halves with the step:
    # 0.068 -> 0.038 mm, towards RK4's 0.0225.
    model = load_model("martini")
    plan = plan_task(model, load_task("l-path"))
    profile = load_container("martini").rim_profile()
    residual = {}
    for integrator in ("RK4", "implicitfast"):
        for rate in (1000.0, 2000.0):
            options = EpisodeOptions(physics_rate=rate, pose_rate=0.0, integrator=integrator)
            record = run_episode(model, plan, profile, options=options).record
            residual[integrator, rate] = record["residual_elevation_mm"]
    assert residual["RK4", 1000.0] == pytest.approx(residual["RK4", 2000.0], rel=0.02)
    assert residual["implicitfast", 1000.0] > 1.5 * residual["implicitfast", 2000.0]
    assert residual["implicitfast", 2000.0] > 1.5 * residual["RK4", 2000.0]


def test_a_torque_shifted_to_the_reference_time_stays_within_its_limit():
    # RK4's command leads the reference by half a step; the torque reported at t_k takes that lead
    # out (kp times it), but never past the servo's limit: 8.9 N m sensed, lead worth -0.5 N m, limit 9.
    from sloshtray.sim.episode.rollout import _torques_at_reference

    sensed, offset, limit = (
        np.array([[8.9, -8.9, 9.0, 1.0]]),
        np.array([[-0.5, 0.5, 1.0, 0.25]]),
        9.0,
    )
    np.testing.assert_array_equal(
        _torques_at_reference(sensed, offset, np.full(4, limit)), [[9.0, -9.0, 9.0, 0.75]]
    )
