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

from sloshtray.control.task.spatial_plan import plan_task
from sloshtray.control.task.task import load_task
from sloshtray.identification.model_source import load_model
from sloshtray.sim.cli import main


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
