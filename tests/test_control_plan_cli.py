"""``sloshtray plan``: outputs, --compare, --fastest, and bad requests (exit 2, no output left)."""

import json

import numpy as np
import pytest

import sloshtray
from sloshtray.files import read_csv_header
from sloshtray.identification.analytic import cylinder_model
from sloshtray.identification.model_json import write_model
from sloshtray.sim import cli
from sloshtray.units import unit_of


@pytest.fixture
def main():
    return cli.main  # a command imports only its own module


@pytest.fixture(scope="module")
def model_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("model") / "cylinder.json"
    write_model(cylinder_model(0.04, 0.05, 3), path)
    return path


def test_plan_writes_csv_json_and_plot(main, model_file, tmp_path, capsys):
    out, summary, plot = tmp_path / "traj.csv", tmp_path / "plan.json", tmp_path / "plan.png"
    code = main(
        ["plan", str(model_file), "--out", str(out), "--json", str(summary), "--plot", str(plot)]
    )
    assert code == 0
    assert "tray length L_T   43." in capsys.readouterr().out
    lines = out.read_text().splitlines()
    head = read_csv_header(lines)
    assert head["schema"] == "sloshtray.trajectory/1" and unit_of("phi_2", head["units"]) == "rad"
    assert head["sloshtray_version"] == sloshtray.__version__
    body = [line for line in lines if not line.startswith("#")]
    names = ["t", "x_P", "xd_P", "xdd_P", "phi", "phid", "phidd", "phi_1", "phi_2", "phi_3"]
    assert body[0].split(",") == [*names, "x_O", "z_O"]
    table = np.loadtxt(body[1:], delimiter=",")
    record = json.loads(summary.read_text())
    assert record["schema"] == "sloshtray.plan/1"
    assert table[-1, 1] == pytest.approx(record["pivot_distance"]) and table[-1, 0] > 1.6
    assert table[-1, -2:] == pytest.approx([0.45, 0.0], abs=1e-11)  # the container at rest
    for key in (
        "method",
        "tray_length",
        "duration",
        "distance",
        "max_pitch",
        "max_acceleration",
        "residual_rad",
        "peak_rad",
        "residual_elevation_mm",
        "peak_elevation_mm",
    ):
        assert key in record
    assert len(record["residual_rad"]) == 3 and max(record["residual_rad"][:2]) < 1e-9
    assert plot.stat().st_size > 10_000


def test_compare_and_fastest(main, model_file, tmp_path, capsys):
    summary = tmp_path / "all.json"
    assert main(["plan", str(model_file), "--compare", "--json", str(summary)]) == 0
    document = json.loads(summary.read_text())
    assert document["schema"] == "sloshtray.plan-comparison/1"
    assert document["sloshtray_version"] == sloshtray.__version__
    assert [r["method"] for r in document["plans"]] == [
        "tray",
        "tray-robust",
        "tray-untuned",
        "upright",
        "zv",
        "zvd",
        "waiter",
    ]
    capsys.readouterr()
    assert (
        main(
            [
                "plan",
                str(model_file),
                "--fastest",
                "--no-robot-limits",  # the analytic model has no glass for the robot
                "--max-pitch",
                "0.3",
                "--json",
                str(summary),
            ]
        )
        == 0
    )
    record = json.loads(summary.read_text())
    assert record["max_pitch"] <= 0.3 and record["duration"] < 1.6
    assert max(record["residual_rad"][:2]) < 1e-9


@pytest.mark.parametrize(
    "options, field",
    [
        (["--duration", "0"], "duration"),
        (["--control-modes", "4"], "control modes"),
        (["--tray-mass", "1e-5", "--pivot-height", "0.05"], "tray length"),
    ],
)
def test_bad_requests_exit_2_and_leave_no_file(main, model_file, tmp_path, capsys, options, field):
    out = tmp_path / "traj.csv"
    assert (
        main(
            [
                "plan",
                str(model_file),
                "--out",
                str(out),
                "--json",
                str(tmp_path / "s.json"),
                *options,
            ]
        )
        == 2
    )
    error = capsys.readouterr().err.strip()
    assert error.startswith("sloshtray plan: error:") and field in error and error.count("\n") == 0
    assert list(tmp_path.iterdir()) == []


def test_unwritable_outputs_are_refused_before_any_work(main, model_file, tmp_path, capsys):
    """A folder as --json, or a path under a file, is one sentence and exit 2; no other output."""
    (tmp_path / "a-folder").mkdir()
    (tmp_path / "a-file").write_text("")
    for bad in (tmp_path / "a-folder", tmp_path / "a-file" / "x.json"):
        out = tmp_path / "traj.csv"
        assert main(["plan", str(model_file), "--out", str(out), "--json", str(bad)]) == 2
        assert str(bad) in capsys.readouterr().err
        assert not out.exists()
