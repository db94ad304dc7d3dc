"""``sloshtray episode martini --task l-path``: the L path's bend in MuJoCo, with the tray designed for the
time-varying axial specific force (control/task/varying_gravity.py).

References: the constant-g design's own linear check (mode 2 keeps 7.8e-3 rad there, which MuJoCo
reproduced, 6.8e-3) and the container upright along the same path and time law (linear check).
"""

from __future__ import annotations

import json

from sloshtray.control.task.spatial_plan import plan_task
from sloshtray.control.task.task import load_task
from sloshtray.identification.model_source import load_model
from sloshtray.sim.cli import main


def test_the_l_path_in_mujoco_keeps_little_of_mode_2(tmp_path):
    record_path = tmp_path / "l.json"
    assert main(["episode", "martini", "--task", "l-path", "--json", str(record_path)]) == 0
    record = json.loads(record_path.read_text())
    model, task = load_model("martini"), load_task("l-path")
    constant_g = plan_task(model, task, varying_g=False).summary
    upright = plan_task(model, task, method="upright").summary
    assert record["residual_rad"][1] < 0.2 * constant_g["residual_rad"][1]
    assert record["residual_elevation_mm"] < upright["residual_elevation_mm"] / 10
    assert record["peak_elevation_mm"] < 0.5
    assert record["max_deviation_mm"] <= 20.0
