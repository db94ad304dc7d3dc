"""``sloshtray episode martini --start … --goal … --yaw …``: a task in 3-D on the UR3e in MuJoCo.

One short climbing, turning task (0.22 m diagonally, 0.05 m up, 1 rad of yaw in 1.6 s) with both files.
References: the linear pendulum model driven by the container motion MuJoCo produced, in the frame
that does not yaw (the liquid, and MuJoCo's point masses on two hinges, do not follow a turn about
the glass axis: in the yawing container frame the same comparison is off by 26 % RMS on the Martini
task); the plan's own tilt and path (an independent computation from the task). The .rrd is read back
with rerun's reader.
"""

from __future__ import annotations

import collections
import json

import numpy as np
import pytest
import rerun as rr
from units_check import assert_units_declared

from sloshtray.control.task.spatial_plan import plan_task
from sloshtray.control.task.task import task_from_mapping
from sloshtray.identification.model_source import load_model
from sloshtray.sim.cli import main

START, GOAL, YAW, DURATION, HOLD = [0.25, -0.1, 0.20], [0.35, 0.1, 0.25], [0.0, 1.0], 1.6, 1.6
PHYSICS_RATE = 1000.0
TASK = [f"--start={START[0]},{START[1]},{START[2]}", "--goal", ",".join(map(str, GOAL))]
TASK += ["--yaw", ",".join(map(str, YAW)), "--duration", str(DURATION), "--hold", str(HOLD)]


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    """The CLI run, its record and the .rrd's rows: {entity: (times [s], values)} and static ones."""
    folder = tmp_path_factory.mktemp("task_episode")
    rrd, record = folder / "task.rrd", folder / "task.json"
    status = main(["episode", "martini", *TASK, "--rrd", str(rrd), "--json", str(record)])
    assert_units_declared(record)
    series: dict[str, tuple[list, list]] = collections.defaultdict(lambda: ([], []))
    static: dict[str, dict] = {}
    for chunk in rr.chunk.RrdReader(rrd).stream():
        batch = chunk.to_record_batch().to_pydict()
        if chunk.is_static:
            static.setdefault(chunk.entity_path, {}).update(batch)
            continue
        column = next(n for n in batch if n.endswith(("scalars", "quaternion")))
        times, values = series[chunk.entity_path]
        times += [t.total_seconds() for t in batch["time"]]
        values += [v[0] for v in batch[column]]
    arrays = {e: (np.array(t), np.array(v)) for e, (t, v) in series.items()}
    return status, json.loads(record.read_text()), arrays, static


@pytest.fixture(scope="module")
def plan():
    task = task_from_mapping({"start": START, "goal": GOAL, "yaw": YAW, "duration": DURATION})
    return plan_task(load_model("martini"), task, hold=HOLD)


def test_the_task_leaves_little_slosh_and_matches_the_linear_model(run):
    status, record, _, _ = run
    assert status == 0
    assert record["residual_elevation_mm"] < 0.05
    assert record["embedding_rms"] < 0.05  # the non-yawing frame: the turn is not followed
    assert record["goal_error_mm"] < 0.1 and record["max_deviation_mm"] < 5.0
    assert record["turn"] == pytest.approx(1.0)


def test_the_recording_has_both_axes_and_the_tilts_of_the_plan(run, plan):
    _, record, series, _ = run
    samples = round(record["sim_seconds"] * PHYSICS_RATE) + 1
    n = load_model("martini").n_pendulums
    entities = [f"/slosh/phi_{i}_x" for i in range(1, n + 1)] + ["/tilt/x", "/tilt/y"]
    entities += ["/slosh/elevation_y/0", "/slosh/elevation_y/1"]
    for entity in entities:
        assert series[entity][0].size == samples, entity
    # MuJoCo's tilt towards +x and +y against the plan's: the axis leans by |φ| towards (φ_x, φ_y).
    tilt = plan.trajectory.tilt[0]
    size = np.maximum(np.hypot(tilt[:, 0], tilt[:, 1]), 1e-300)
    for k, axis in enumerate("xy"):
        expected = np.arctan2(np.sin(size) * tilt[:, k] / size, np.cos(size))
        t, measured = series[f"/tilt/{axis}"]
        assert np.abs(expected).max() > 0.03, axis  # both tilt angles move
        assert np.abs(np.interp(plan.trajectory.t, t, measured) - expected).max() < 1e-3, axis


def test_the_free_surface_tilts_in_2d_and_the_paths_are_3d(run, plan):
    _, _, series, static = run
    _, quaternions = series["/world/bodies/glass-glass/free_surface"]
    assert np.abs(quaternions[:, 0]).max() > 1e-4 and np.abs(quaternions[:, 1]).max() > 1e-4
    planned = np.array(static["/world/paths/planned"]["LineStrips3D:strips"][0][0])
    actual = np.array(static["/world/paths/actual"]["LineStrips3D:strips"][0][0])
    assert np.allclose(planned[0], START, atol=1e-6) and np.allclose(planned[-1], GOAL, atol=1e-6)
    assert np.ptp(planned[:, 2]) > 0.04 and np.ptp(planned[:, 1]) > 0.19  # it climbs sideways
    assert np.allclose(actual[[0, -1]], [START, GOAL], atol=1e-4)
    every = round(PHYSICS_RATE / plan.sample_rate)  # the plan's samples are physics steps
    assert np.abs(planned[::every] - plan.trajectory.container_origin()).max() < 1e-6


@pytest.mark.parametrize(
    ("extra", "words"),
    [
        (["--task", "martini", "--direction", "1,0"], "--direction is for the straight line"),
        (["--task", "martini", "--robot", "nosuch"], "nosuch"),
    ],
)
def test_bad_task_episodes_exit_2_without_files(tmp_path, capsys, extra, words):
    record = tmp_path / "bad.json"
    assert main(["episode", "martini", *extra, "--json", str(record)]) == 2
    assert words in capsys.readouterr().err
    assert not record.exists()


def test_the_episode_of_a_fastest_task_runs_at_the_duration_that_meets_its_limit(tmp_path, capsys):
    # 4 cm sideways, fastest within 0.1 rad (the bound: the third pendulum's peak angle, the tilt
    # stays at 0.07 rad and the arm's limits are far off). The glass MuJoCo carried swings to that
    # limit: the episode ran the search's fastest plan.
    task, record = tmp_path / "fast.toml", tmp_path / "fast.json"
    task.write_text("start = [0.30, -0.02, 0.20]\ngoal = [0.30, 0.02, 0.20]\nfastest = true\n")
    args = ["episode", "martini", "--task", str(task), "--max-pitch", "0.1", "--json", str(record)]
    args += ["--sample-rate", "250", "--physics-rate", "500"]  # the search judged at 250 Hz
    assert main(args) == 0
    result = json.loads(record.read_text())
    assert result["fastest_bound"]["name"] == "pendulum angle"
    assert result["fastest_bound"]["value"] == pytest.approx(0.1, rel=3e-3)
    assert max(result["peak_rad"]) == pytest.approx(0.1, rel=1e-2)  # MuJoCo's pendulums
    assert result["max_pitch"] < 0.1
    assert result["max_joint_speed_ratio"] < 1 and result["max_torque_ratio"] < 1
    assert f"fastest tray task: {result['duration']:.4g} s" in capsys.readouterr().out
