"""A container motion with its own timing, run as a plan (control/task/given_timing.py): linear and MuJoCo.

References: the planner's linear check of a task (its analytic pose jets, the vertical term) against
the same poses handed over as samples (finite differences, the sampled linear model); MuJoCo's
pendulums and wall elevation on the UR3e (``episode --trajectory``, a file in the replay format)
against the planner's linear check of the same move.
"""

from __future__ import annotations

import json

import numpy as np
import pytest

from sloshtray.control.task.given_timing import given_timing_plan
from sloshtray.control.task.spatial_plan import plan_task
from sloshtray.control.task.task import task_from_mapping
from sloshtray.errors import InputError
from sloshtray.identification.model_source import load_model
from sloshtray.sim.cli import main

TASK = {"start": [0.30, -0.05, 0.20], "goal": [0.30, 0.05, 0.21], "duration": 1.0}
SMALL = {**TASK, "start": [0.30, -0.02, 0.20], "goal": [0.30, 0.02, 0.21]}  # MuJoCo: φ_1 ~ 0.15 rad


@pytest.fixture(scope="module")
def model():
    return load_model("martini")


def _as_given(model, plan):
    """The plan's container poses during the move, handed over as timed samples."""
    tr = plan.trajectory
    move = tr.t <= tr.duration
    return given_timing_plan(
        model,
        tr.t[move],
        tr.container_origin()[move],
        tr.container_rotation()[move],
        name="copy",
        hold=tr.hold,
    )


@pytest.mark.parametrize("method", ["upright", "tray"])
def test_the_samples_of_a_plan_slosh_as_the_plan(model, method):
    plan = plan_task(model, task_from_mapping(TASK), method=method)
    given = _as_given(model, plan)
    ours, theirs = plan.summary, given.summary
    assert given.method == "given" and given.duration == pytest.approx(plan.duration)
    assert theirs["max_pitch"] == pytest.approx(ours["max_pitch"], abs=1e-9)
    assert theirs["peak_elevation_mm"] == pytest.approx(ours["peak_elevation_mm"], rel=0.03)
    if method == "upright":  # the tray's residual is the vertical term's, which the samples lack
        assert theirs["residual_elevation_mm"] == pytest.approx(
            ours["residual_elevation_mm"], rel=0.01
        )


def _write_trajectory(path, t, positions, quaternions):
    """The replay format: displacement from the start and orientation, scalar-last quaternions."""
    table = np.column_stack([t, positions - positions[0], quaternions])
    np.savetxt(path, table, delimiter=",", header="t_s,x_m,y_m,z_m,qx,qy,qz,qw", comments="")


def test_an_episode_of_a_trajectory_file_sloshes_as_the_linear_model(model, tmp_path):
    # The upright plan's move (φ_1 ~ 0.15 rad), written with 0.2 s of rest before and after, driven
    # by `episode --trajectory`; against the planner's own linear check of that move.
    plan = plan_task(model, task_from_mapping(SMALL), method="upright")
    tr = plan.trajectory
    move = tr.t <= tr.duration
    rest = round(0.2 * plan.sample_rate)
    positions = np.pad(tr.container_origin()[move], ((rest, rest), (0, 0)), mode="edge")
    t = np.arange(positions.shape[0]) / plan.sample_rate
    quaternions = np.tile([0.0, 0.0, 0.0, 1.0], (t.size, 1))
    csv, record = tmp_path / "move_trajectory.csv", tmp_path / "move.json"
    _write_trajectory(csv, t, positions, quaternions)
    start = ",".join(f"{v:g}" for v in SMALL["start"])
    args = ["episode", "martini", "--trajectory", str(csv), f"--start={start}"]
    assert main([*args, "--json", str(record)]) == 0
    result = json.loads(record.read_text())
    assert result["method"] == "given" and result["task"] == "move"
    assert result["duration"] == pytest.approx(tr.duration, abs=1e-9)  # the rests left out
    assert result["max_tracking_error_mm"] < 0.1
    assert result["embedding_rms"] < 0.04  # measured 0.029 (large-angle terms: 0.064 at 2.5x)
    linear = plan.summary
    assert result["peak_elevation_mm"] == pytest.approx(linear["peak_elevation_mm"], rel=0.02)
    assert result["residual_elevation_mm"] == pytest.approx(
        linear["residual_elevation_mm"], rel=0.02
    )


def test_bad_trajectory_episodes_exit_2_without_files(tmp_path, capsys):
    csv, record = tmp_path / "bad_trajectory.csv", tmp_path / "bad.json"
    _write_trajectory(csv, np.arange(3) * 0.002, np.zeros((3, 3)), [[0, 0, 0, 1]] * 3)
    bad = [
        (["--task", "martini"], "--trajectory gives its own path and timing"),
        ([], "does not move"),
    ]
    for extra, words in bad:
        assert (
            main(["episode", "martini", "--trajectory", str(csv), *extra, "--json", str(record)])
            == 2
        )
        assert words in capsys.readouterr().err
        assert not record.exists()
    csv.write_text("t_s,x_m,y_m,z_m,qx,qy,qz,qw\n0,0,0,0,0,0,0,1\n0.002,nan,0,0,0,0,0,1\n")
    assert main(["episode", "martini", "--trajectory", str(csv), "--json", str(record)]) == 2
    assert "non-finite" in capsys.readouterr().err and not record.exists()


@pytest.mark.parametrize(
    ("t", "words"),
    [
        (np.array([0.0, 0.002, 0.005, 0.006]), "uniform samples"),
        (np.array([0.0, 0.002, np.nan, 0.006]), "NaN"),
        (np.array([0.0]), "T >= 2"),
    ],
)
def test_bad_timed_motions_get_one_sentence(model, t, words):
    positions = np.zeros((t.size, 3))
    rotations = np.tile(np.eye(3), (t.size, 1, 1))
    with pytest.raises(InputError, match=words):
        given_timing_plan(model, t, positions, rotations)
