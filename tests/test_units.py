"""The units of the files the command line writes: stated once per file, every number covered, the
same field in the same unit in every file, lengths in m, elevations in mm, angles in rad (no degree)."""

from __future__ import annotations

import json

import pytest
from units_check import assert_units_declared

from sloshtray.identification.analytic import cylinder_model
from sloshtray.identification.model_json import write_model
from sloshtray.sim.cli import main
from sloshtray.units import FIELD_UNITS

ROBUST = ["--json", "robust.json", "--csv", "robust.csv"]


@pytest.fixture(scope="module")
def outputs(tmp_path_factory):
    """One file of each cheap writer, on the analytic cylinder (the FE, MuJoCo and replay writers
    are checked by their own tests, on the files those write)."""
    folder = tmp_path_factory.mktemp("units")
    model = cylinder_model(0.04, 0.05, 3)
    model.container.update(source="cylinder", name="cylinder")
    write_model(model, folder / "model.json")
    m = str(folder / "model.json")
    (folder / "task.toml").write_text(
        "start = [0.3, -0.1, 0.2]\ngoal = [0.3, 0.1, 0.25]\nduration = 1\n"
    )
    runs = [
        ["plan", m, "--out", "trajectory.csv", "--json", "plan.json"],
        ["plan", m, "--compare", "--json", "compare.json"],
        ["evaluate", "trajectory.csv", m, "--json", "evaluate.json"],
        [
            "plan",
            m,
            "--task",
            str(folder / "task.toml"),
            "--out",
            "task.csv",
            "--json",
            "task.json",
        ],
        ["robustness", m, "--frequency-error", "-0.1,0,0.1", "--method", "tray,upright", *ROBUST],
        ["sweep", m, "--tray-mass", "0.3", "--duration", "1.6", "--out", "sweep.csv"],
        ["modes", "cylinder", "--count", "2", "--mesh-size", "0.01", "--json", "modes.json"],
    ]
    for words in runs:
        words = [
            str(folder / w) if w.endswith((".json", ".csv")) and "/" not in w else w for w in words
        ]
        assert main([*words, *(["--workers", "1"] if words[0] == "sweep" else [])]) == 0, words
    return folder


def test_every_number_of_every_file_has_one_unit_the_same_across_files(outputs):
    seen: dict[str, tuple[object, str]] = {}
    for path in sorted(p for p in outputs.iterdir() if p.suffix != ".toml"):
        for name, unit in assert_units_declared(path).items():
            first = seen.setdefault(name, (unit, path.name))
            assert first[0] == unit, (
                f"'{name}' is in {first[0]} in {first[1]}, {unit} in {path.name}"
            )
    assert len(seen) > 40
    conventions = {
        "residual_elevation_mm": "mm",
        "peak_elevation_mm": "mm",
        "tray_length": "m",
        "tray_length_mm": "mm",
        "distance": "m",
        "distance_mm": "mm",
        "pivot_height": "m",
        "pivot_height_mm": "mm",
        "max_pitch": "rad",
        "phi": "rad",
        "duration": "s",
        "tray_mass": "kg",
    }
    assert {name: seen[name][0] for name in conventions} == conventions
    text = " ".join(json.dumps(FIELD_UNITS).split())
    assert "deg" not in text and "°" not in text


def test_the_check_fails_on_a_number_without_a_unit_or_outside_the_vocabulary(outputs, tmp_path):
    document = json.loads((outputs / "plan.json").read_text())
    document["tray_length_inches"] = 1.7
    (tmp_path / "bad.json").write_text(json.dumps(document))
    with pytest.raises(AssertionError, match="tray_length_inches' has no declared unit"):
        assert_units_declared(tmp_path / "bad.json")
    document = json.loads((outputs / "plan.json").read_text())
    document["units"]["max_pitch"] = "deg"
    document["units"] = {"max_pitch": "deg", **document["units"]}
    (tmp_path / "deg.json").write_text(json.dumps(document))
    with pytest.raises(AssertionError, match="not in the vocabulary"):
        assert_units_declared(tmp_path / "deg.json")
    lines = (outputs / "sweep.csv").read_text().splitlines()
    (tmp_path / "none.csv").write_text("\n".join(line for line in lines if "units" not in line))
    with pytest.raises(AssertionError, match="states no units"):
        assert_units_declared(tmp_path / "none.csv")
