"""The scripts in examples/ run with public names only, and the Martini chain gives the README's table.

Each script runs as ``__main__`` (runpy, in this process: its imports are already paid for), with
small settings so the file stays fast.
"""

import ast
import re
import runpy
import sys
from pathlib import Path

import pytest

import sloshtray

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"
README = EXAMPLES.parent / "README.md"


@pytest.fixture
def run_example(monkeypatch, capsys):
    def run(name: str, *args: str) -> str:
        monkeypatch.setattr(sys, "argv", [name, *args])
        capsys.readouterr()
        runpy.run_path(str(EXAMPLES / name), run_name="__main__")
        return capsys.readouterr().out

    return run


@pytest.mark.parametrize("path", sorted(EXAMPLES.glob("*.py")), ids=lambda p: p.name)
def test_examples_use_only_public_names(path):
    tree = ast.parse(path.read_text())
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom):
            assert not (node.module or "").startswith("sloshtray"), f"{path.name}: {node.module}"
        if isinstance(node, ast.Import):
            assert all(a.name == "sloshtray" for a in node.names if "sloshtray" in a.name)
        if isinstance(node, ast.Attribute) and isinstance(node.value, ast.Name):
            if node.value.id == "st":
                assert node.attr in sloshtray.__all__ or node.attr == "__file__", node.attr


def _numbers(cell: str) -> list[str]:
    """The numbers written in a table cell, as written ("0.0065 / 0.18" -> ["0.0065", "0.18"])."""
    return re.findall(r"\d+(?:\.\d+)?(?:e-?\d+)?", cell)


def _last_digit(number: str) -> float:
    """One unit of the last digit written: "0.190" -> 0.001, "2.5e-4" -> 1e-5, "16.5" -> 0.1."""
    mantissa, _, exponent = number.partition("e")
    decimals = len(mantissa.partition(".")[2])
    return 10.0 ** (int(exponent or 0) - decimals)


def _table(lines: list[str], header_rows: int = 0) -> dict[str, list[str]]:
    """Markdown table rows by the method in the first cell (backticks and notes dropped)."""
    rows = {}
    for line in lines[header_rows:]:
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        rows[cells[0].strip("`").split("`")[0].strip()] = cells[1:]
    return rows


def readme_martini_table() -> dict[str, list[str]]:
    """README "Results on the Martini glass": method -> L_T, linear check, MuJoCo, FE cells."""
    section = README.read_text().split("## Results on the Martini glass", 1)[1]
    lines = [line for line in section.split("\n\n")[2].splitlines() if line.startswith("| `")]
    return _table(lines)


def test_martini_chain_reproduces_the_readme_table(run_example):
    # Every plan column, and the MuJoCo column of the paper's tray row (one short episode; the FE
    # transient column is the validate command's, left out here for time).
    out = run_example("martini_chain.py", "--simulate", "tray", "--no-fe")
    produced, readme = _table(out.splitlines(), header_rows=2), readme_martini_table()
    assert set(produced) == set(readme)
    checked = [(method, column) for method in readme for column in (0, 1)] + [("tray", 2)]
    for method, column in checked:
        written = _numbers(readme[method][column])
        values = [float(v) for v in _numbers(produced[method][column])]
        assert len(values) == len(written), (method, column)
        for value, number in zip(values, written, strict=True):
            # Both sides rounded: one unit of the README's last digit apart at most.
            assert abs(value - float(number)) <= _last_digit(number) * 1.0001, (
                method,
                number,
                value,
            )
    assert produced["upright"][2] == ""  # only the tray row ran in MuJoCo


def test_compare_methods_replay_and_small_sweep_run(run_example, tmp_path):
    table = run_example("compare_methods.py", "--plot", str(tmp_path / "m.png"))
    assert "waiter" in table and (tmp_path / "m.png").stat().st_size > 10_000
    replay = run_example("replay_measurement.py")
    assert "peak height measured 22.1 mm" in replay  # the shipped RD_2D trace
    sweep = run_example("small_sweep.py", "--out", str(tmp_path / "s.csv"))
    assert len(sweep.splitlines()) == 1 + 6  # header and 3 x 2 points


def test_custom_glass_from_a_profile_identifies_and_plans(run_example):
    out = run_example("custom_glass.py", "--mesh-size", "0.008")
    assert "tray length L_T" in out and "residual elevation" in out
