"""``sloshtray evaluate``: a plan's CSV run on its own model and on another, and bad trajectory files.

References: the plan's own linear check (the same trajectory must give the same figures after the CSV
round trip), and, for an upright move on a model with its first frequency off, the free-oscillator
residual |∫ ẍ_O e^{−jωt} dt| / (l ω) computed by quadrature from the CSV's acceleration column.
"""

import json
import re

import numpy as np
import pytest

import sloshtray
from sloshtray.control.sensitivity import with_frequency_error
from sloshtray.identification.analytic import cylinder_model
from sloshtray.identification.model_json import write_model
from sloshtray.sim import cli


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    folder = tmp_path_factory.mktemp("evaluate")
    model = cylinder_model(0.04, 0.05, 3)
    write_model(model, folder / "cylinder.json")
    write_model(with_frequency_error(model, 0.03), folder / "off.json")
    for method in ("tray", "upright"):
        args = ["plan", str(folder / "cylinder.json"), "--method", method]
        args += ["--out", str(folder / f"{method}.csv"), "--json", str(folder / f"{method}.json")]
        assert cli.main(args) == 0
    return folder


def _evaluate(files, trajectory, model, capsys) -> dict:
    out = files / "evaluated.json"
    code = cli.main(["evaluate", str(trajectory), str(files / model), "--json", str(out)])
    capsys.readouterr()
    assert code == 0
    return json.loads(out.read_text())


def test_evaluate_on_the_plans_own_model_reports_what_plan_reported(files, capsys):
    for method in ("tray", "upright"):
        plan = json.loads((files / f"{method}.json").read_text())
        figures = _evaluate(files, files / f"{method}.csv", "cylinder.json", capsys)
        scale = max(plan["residual_rad"])
        assert np.allclose(
            figures["residual_rad"], plan["residual_rad"], rtol=1e-4, atol=1e-4 * scale
        )
        assert figures["peak_rad"] == pytest.approx(plan["peak_rad"], rel=1e-6)
        assert figures["residual_elevation_mm"] == pytest.approx(
            plan["residual_elevation_mm"], rel=1e-4
        )
        assert figures["pivot_height"] == pytest.approx(0.234 if method == "tray" else 0.0)


def test_the_evaluation_figure_is_titled_and_every_line_labelled(files):
    from figure_checks import assert_titled_and_labelled

    from sloshtray.control.plan_plot import evaluation_figure
    from sloshtray.control.trajectory import read_csv
    from sloshtray.control.trajectory_check import rechecked

    model = sloshtray.load_model(str(files / "off.json"))
    trajectory = rechecked(model, read_csv(files / "tray.csv", model.g), np.zeros(3))
    fig = evaluation_figure(model, trajectory, "tray.csv on off")
    assert_titled_and_labelled(fig, "Linear check: tray.csv on off")
    assert [line.get_label() for line in fig.axes[1].get_lines()][:3] == [
        "mode 1",
        "mode 2",
        "mode 3",
    ]


def test_files_carry_schema_and_version_and_older_files_without_them_are_read(files, capsys):
    figures = _evaluate(files, files / "tray.csv", "cylinder.json", capsys)
    assert figures["schema"] == "sloshtray.evaluation/1"
    assert figures["sloshtray_version"] == sloshtray.__version__
    model = json.loads((files / "cylinder.json").read_text())
    assert model["schema"] == "sloshtray.pendulum-model/1"
    assert model["sloshtray_version"] == sloshtray.__version__
    # As older versions wrote them: a model JSON without the version, a CSV without its head.
    del model["sloshtray_version"]
    (files / "older.json").write_text(json.dumps(model))
    lines = (files / "tray.csv").read_text().splitlines()
    (files / "older.csv").write_text("\n".join(line for line in lines if line[0] != "#") + "\n")
    older = _evaluate(files, files / "older.csv", "older.json", capsys)
    assert older["residual_rad"] == figures["residual_rad"]


def test_evaluate_on_another_model_matches_the_free_oscillator_residual(files, capsys):
    off = with_frequency_error(cylinder_model(0.04, 0.05, 3), 0.03)
    figures = _evaluate(files, files / "upright.csv", "off.json", capsys)
    lines = (files / "upright.csv").read_text().splitlines()
    table = np.loadtxt([line for line in lines if not line.startswith("#")][1:], delimiter=",")
    t, acceleration = table[:, 0], table[:, 3]
    pendulum, omega = off.pendulums[0], off.natural_frequencies[0]
    integrand = acceleration * np.exp(-1j * omega * t)
    transform = np.sum((integrand[1:] + integrand[:-1]) / 2 * np.diff(t))  # ẍ vanishes at both ends
    assert figures["residual_rad"][0] == pytest.approx(
        abs(transform) / (pendulum.l * omega), rel=1e-4
    )
    tray = _evaluate(files, files / "tray.csv", "off.json", capsys)
    assert (
        tray["residual_rad"][0]
        > 1e3 * json.loads((files / "tray.json").read_text())["residual_rad"][0]
    )


def _broken(files, tmp_path, edit) -> str:
    # Without the '# key: value' head, as older versions wrote it: still read.
    lines = [line for line in (files / "tray.csv").read_text().splitlines() if line[0] != "#"]
    path = tmp_path / "broken.csv"
    path.write_text("\n".join(edit(lines)) + "\n")
    return str(path)


def _without_column(name: str):
    def edit(lines):
        k = lines[0].split(",").index(name)
        return [",".join(c for j, c in enumerate(line.split(",")) if j != k) for line in lines]

    return edit


def _set_cell(row: int, name: str, value: str):
    def edit(lines):
        k = lines[0].split(",").index(name)
        cells = lines[row].split(",")
        cells[k] = value
        return [*lines[:row], ",".join(cells), *lines[row + 1 :]]

    return edit


@pytest.mark.parametrize(
    ("edit", "message"),
    [
        (_without_column("x_O"), "has no column 'x_O'"),
        (_set_cell(5, "phi", "nan"), "column 'phi' at row 5 of .* is nan"),
        (_set_cell(7, "xdd_P", "inf"), "column 'xdd_P' at row 7 of .* is inf"),
        (_set_cell(3, "phid", "abc"), "column 'phid' at row 3 of .* is not a number: 'abc'"),
        (
            _set_cell(6, "x_P", "1e308"),
            "column 'x_P' of .* must lie within ±1000 m, not 1e\\+308 m at row 6",
        ),
        (_set_cell(9, "t", "0.00805"), "column 't' of .* is not uniform: row 9"),
    ],
)
def test_bad_trajectory_files_are_refused_naming_column_and_row(
    files, tmp_path, capsys, edit, message
):
    out = tmp_path / "out.json"
    path = _broken(files, tmp_path, edit)
    code = cli.main(["evaluate", path, str(files / "cylinder.json"), "--json", str(out)])
    error = capsys.readouterr().err
    assert code == 2 and not out.exists()
    assert error.count("\n") == 1
    assert re.search(message, error), error
