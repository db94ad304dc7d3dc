"""A container motion with its own timing, run as a plan (control/task/given_timing.py): linear and MuJoCo.

References: the planner's linear check of a task (its analytic pose jets, the vertical term) against
the same poses handed over as samples (finite differences, the sampled linear model); MuJoCo's
pendulums and wall elevation on the UR3e against the linear model of the commanded samples.
"""

from __future__ import annotations

import numpy as np
import pytest

from sloshtray.control.task.given_timing import given_timing_plan
from sloshtray.control.task.spatial_plan import plan_task
from sloshtray.control.task.task import task_from_mapping
from sloshtray.errors import InputError
from sloshtray.identification.model_source import container_of, load_model
from sloshtray.sim.episode.run import EpisodeOptions, run_episode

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


def test_an_episode_of_a_given_timing_sloshes_as_its_linear_model(model):
    given = _as_given(model, plan_task(model, task_from_mapping(SMALL), method="upright"))
    profile = container_of(model, "martini", "the test").rim_profile()
    record = run_episode(model, given, profile, options=EpisodeOptions(pose_rate=0.0)).record
    assert record["method"] == "given"
    assert record["max_tracking_error_mm"] < 0.1
    assert record["embedding_rms"] < 0.04  # measured 0.029 (large-angle terms: 0.064 at 2.5x)
    linear = given.summary
    assert record["peak_elevation_mm"] == pytest.approx(linear["peak_elevation_mm"], rel=0.02)
    assert record["residual_elevation_mm"] == pytest.approx(
        linear["residual_elevation_mm"], rel=0.02
    )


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
