"""Runs that only look successful: sweeps that repeat values, run twice at once, cannot reach dask
or lose points (issue 16, class 8), and an episode that cannot follow its plan (class 12)."""

import os
import resource

import pytest

from sloshtray.identification.analytic import cylinder_model
from sloshtray.identification.model_json import model_to_dict, write_model
from sloshtray.sim.cli import main
from sloshtray.sim.sweep import runner
from sloshtray.sim.sweep.point import SweepOptions, open_sweep_store
from sloshtray.sim.sweep.store import read_rows


@pytest.fixture(scope="module")
def model_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("model") / "cylinder.json"
    write_model(cylinder_model(0.04, 0.05, 3), path)
    return path


def _sweep(model_file, out, *options):
    return main(
        [
            "sweep",
            str(model_file),
            "--tray-mass",
            "0.3",
            "--out",
            str(out),
            "--workers",
            "1",
            *options,
        ]
    )


def test_a_repeated_value_is_one_point(model_file, tmp_path, capsys):
    out = tmp_path / "s.csv"
    assert _sweep(model_file, out, "--duration", "1.6,1.6,1.60") == 0
    assert len(read_rows(out)) == 1
    assert capsys.readouterr().err.startswith("1 points: 1 computed")


def test_a_second_sweep_on_one_file_is_refused(model_file, tmp_path, capsys):
    out = tmp_path / "s.csv"
    record = model_to_dict(cylinder_model(0.04, 0.05, 3))
    with open_sweep_store(out, record, SweepOptions()):  # another sweep holds the file
        assert _sweep(model_file, out, "--duration", "1.6") == 2
    assert "Another sweep is writing" in capsys.readouterr().err
    assert not out.exists()  # the first never wrote a row, so it leaves no file either


def test_an_unreachable_dask_scheduler_is_one_sentence_and_no_file(
    model_file, tmp_path, capsys, monkeypatch
):
    monkeypatch.setattr(
        runner, "DASK_TIMEOUT", 0.5
    )  # the connection is refused: no need to wait 5 s
    out = tmp_path / "s.csv"
    assert _sweep(model_file, out, "--duration", "1.6", "--dask", "tcp://127.0.0.1:9") == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "Cannot reach the dask scheduler" in err[0]
    assert os.listdir(tmp_path) == []


def test_a_sim_sweep_of_a_model_without_its_container_is_refused_before_any_point(
    model_file, tmp_path, capsys
):
    out = tmp_path / "s.csv"  # every point failed on it: one row each, exit 1
    assert _sweep(model_file, out, "--duration", "1.6", "--sim") == 2
    assert "has no field 'container.source', which --sim" in capsys.readouterr().err
    assert not out.exists()


def test_failed_points_keep_their_rows_and_set_the_exit_status(model_file, tmp_path, capsys):
    out = tmp_path / "s.csv"
    assert _sweep(model_file, out, "--duration", "1.6,0.001") == 1
    rows = read_rows(out)
    assert [bool(r["error"]) for r in rows] == [False, True]
    assert "1 of 2 points failed" in capsys.readouterr().err


def test_an_episode_that_cannot_follow_its_plan_fails_in_its_exit_status(tmp_path, capsys):
    """The issue's case: a 1 m glass wall saturates the joints, and MuJoCo's run goes unstable at
    0.668 s ("Nan, Inf or huge value in QACC"; it then reset the state and went on, and the figures
    of that run were reported with exit 3): one sentence, exit 2, no file."""
    record = tmp_path / "e.json"
    options = ["--wall-thickness", "1", "--distance", "0.1", "--duration", "0.6", "--hold", "1.3"]
    assert main(["episode", "martini", *options, "--json", str(record)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "The MuJoCo simulation went unstable at t = 0.668 s" in err
    assert not record.exists()


def test_a_sweep_file_that_is_not_text_or_stops_growing_is_named_and_resumed_whole(
    model_file, tmp_path, capsys
):
    out = tmp_path / "s.csv"
    out.write_bytes(b"\xff\xfe not a sweep\n")
    assert _sweep(model_file, out, "--duration", "1.6") == 2
    assert "s.csv' is not UTF-8" in capsys.readouterr().err  # was a UnicodeDecodeError traceback
    assert out.read_bytes() == b"\xff\xfe not a sweep\n"
    assert _sweep(model_file, "/dev/full", "--duration", "1.6") == 2
    assert "'/dev/full': No space left" in capsys.readouterr().err  # it named no file
    out.unlink()
    assert _sweep(model_file, out, "--duration", "1.6") == 0
    first = read_rows(out)
    soft, hard = resource.getrlimit(resource.RLIMIT_FSIZE)
    resource.setrlimit(resource.RLIMIT_FSIZE, (out.stat().st_size + 100, hard))  # full mid-row
    durations = ["--duration", "1.4,1.5,1.6,1.7"]
    try:
        assert _sweep(model_file, out, *durations) == 2
    finally:
        resource.setrlimit(resource.RLIMIT_FSIZE, (soft, hard))
    assert "s.csv': File too large" in capsys.readouterr().err
    assert read_rows(out) == first and not out.read_text().endswith("\n")  # a torn second row
    assert _sweep(model_file, out, *durations) == 0
    assert "3 computed, 1 already in" in capsys.readouterr().err
    rows = read_rows(out)
    assert rows[0] == first[0] and [r["duration"] for r in rows] == ["1.6", "1.4", "1.5", "1.7"]


def test_a_task_sweep_refuses_to_resume_when_its_path_file_changed(model_file, tmp_path, capsys):
    path, task, out = tmp_path / "p.csv", tmp_path / "t.toml", tmp_path / "s.csv"
    path.write_text("t,x,y,z\n0,0,0,0\n1,0.1,0,0\n2,0.2,0.05,0\n")
    task.write_text('start = [-0.1, 0.3, 0.25]\npath = "p.csv"\nduration = 2\ntolerance = 0.01\n')
    assert _sweep(model_file, out, "--task", str(task), "--duration", "2") == 0
    path.write_text("t,x,y,z\n0,0,0,0\n1,0.1,0,0\n2,0.2,-0.05,0\n")  # the same length, mirrored
    assert _sweep(model_file, out, "--task", str(task), "--duration", "2") == 2
    assert "was written with task = t-" in capsys.readouterr().err  # it took the old row as done
