"""The fastest task is slosh-free and within the linear model (issue 13): the 4 cm move was 0.4506 s
with the third pendulum at 2.48 rad and 1.64 mm of residual elevation; a plan of a duration the
user gives beyond the linear model's range is planned with one warning."""

import pytest

from sloshtray.control.task.fastest import fastest_task
from sloshtray.control.task.spatial_plan import plan_task
from sloshtray.control.task.task import task_from_mapping
from sloshtray.defaults import MAX_PITCH, MAX_RESIDUAL
from sloshtray.identification.model_source import load_model
from sloshtray.sim import cli

RATE = 250.0  # [Hz] the Martini glass's third pendulum at 20 samples a period
SHORT = {"start": [0.30, -0.02, 0.20], "goal": [0.30, 0.02, 0.20]}


@pytest.fixture(scope="module")
def martini():
    return load_model("martini")


def test_the_fastest_4_cm_task_meets_the_residual_bound_and_names_it(martini):
    task = task_from_mapping({**SHORT, "fastest": True})
    duration, bound = fastest_task(
        martini, task, method="tray", max_pitch=MAX_PITCH, max_acceleration=5.0, sample_rate=RATE
    )
    assert bound.name == "residual elevation" and bound.refusal is None
    assert bound.limit == MAX_RESIDUAL and 0.98 < bound.ratio <= 1  # measured 0.995 at 0.681 s
    plans = [
        plan_task(martini, task, duration=d, sample_rate=RATE) for d in (duration, duration - 1e-3)
    ]
    residual = [p.summary["residual_elevation_mm"] for p in plans]
    assert residual[0] <= MAX_RESIDUAL < residual[1]  # the bound binds: 1 ms shorter is beyond it
    assert max(plans[0].summary["peak_rad"]) < MAX_PITCH  # within the linear model
    old = plan_task(martini, task, duration=0.4506, sample_rate=RATE)  # the search's answer before
    assert max(old.summary["peak_rad"]) > 2 and old.summary["residual_elevation_mm"] > 1


def test_an_explicit_duration_beyond_the_linear_model_warns_once(tmp_path, capsys):
    task, record = tmp_path / "short.toml", tmp_path / "short.json"
    task.write_text("start = [0.30, -0.02, 0.20]\ngoal = [0.30, 0.02, 0.20]\nduration = 0.4506\n")
    argv = ["plan", "martini", "--task", str(task), "--no-robot-limits", "--sample-rate", "250"]
    assert cli.main([*argv, "--json", str(record)]) == 0  # asked for: planned, with a warning
    err = capsys.readouterr().err
    assert err.count("\n") == 1
    assert "warning: pendulum 3 swings to 2.48 rad, beyond the linear model's range" in err
    assert record.exists()
    task.write_text("start = [0.30, -0.02, 0.20]\ngoal = [0.30, 0.02, 0.20]\nduration = 1.0\n")
    assert cli.main(argv) == 0
    assert capsys.readouterr().err == ""
