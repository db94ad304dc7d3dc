"""The command line: every registered module is a command under its own name; bad input exits 2."""

import importlib
import math
import subprocess
import sys

import pytest

import sloshtray
from sloshtray.sim.cli import COMMANDS, main


@pytest.mark.parametrize("name", sorted(COMMANDS))
def test_each_command_module_is_registered_under_its_own_name(name):
    module = importlib.import_module(COMMANDS[name])
    assert module.NAME == name
    assert callable(module.add_arguments) and callable(module.run)


def test_help_lists_every_command(capsys):
    with pytest.raises(SystemExit) as exit_info:
        main(["--help"])
    assert exit_info.value.code == 0
    listed = capsys.readouterr().out
    assert all(name in listed for name in COMMANDS)


def test_a_command_imports_only_its_own_module():
    # A fresh interpreter: the parser for `plan` must not import the other commands (nor MuJoCo).
    code = (
        "import sys; from sloshtray.sim.cli import build_parser; "
        "p = build_parser('plan'); assert p.parse_args(['plan', 'm.json']).command == 'plan'; "
        "print(sorted(m for m in sys.modules if m.startswith('sloshtray.sim.cli.') or m == 'mujoco'))"
    )
    loaded = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True
    )
    assert loaded.stdout.strip() == "['sloshtray.sim.cli.plan']"


HEAVY = ("numpy", "scipy", "mujoco", "dm_control", "mink", "skfem", "gmsh", "rerun", "matplotlib")


def test_help_of_every_command_imports_no_numerical_stack():
    # A fresh interpreter, as the console script starts: `sloshtray --help` and every
    # `sloshtray COMMAND --help` declare their options without importing numpy, SciPy, MuJoCo, ...
    code = (
        "import contextlib, io, sys\n"
        "from sloshtray.sim.cli import COMMANDS, main\n"
        "for words in [['--help'], *([name, '--help'] for name in COMMANDS)]:\n"
        "    with contextlib.redirect_stdout(io.StringIO()), contextlib.suppress(SystemExit):\n"
        "        main(words)\n"
        f"print(sorted({{m.split('.')[0] for m in sys.modules}} & set({HEAVY!r})))"
    )
    loaded = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True
    )
    assert loaded.stdout.strip() == "[]"


def test_version_is_the_package_version(capsys):
    with pytest.raises(SystemExit) as exit_info:
        main(["--version"])
    assert exit_info.value.code == 0
    assert capsys.readouterr().out.strip() == f"sloshtray {sloshtray.__version__}"


def test_bad_input_is_one_sentence_and_exit_status_2(tmp_path, capsys):
    (tmp_path / "bad.json").write_text("{")
    assert main(["plan", str(tmp_path / "bad.json")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "bad.json" in err[0] and "not valid JSON" in err[0]


def test_modes_of_the_box_preset_needs_no_model_option(capsys):
    # The box has no axisymmetric section: modes picks the 3-D model itself, as identify does.
    # Rectangular tank (100 mm along x, 50 mm deep): f_1 = sqrt(g k tanh(k h))/(2 pi), k = pi/L.
    assert main(["modes", "box", "--count", "1", "--mesh-size", "0.01"]) == 0
    out = capsys.readouterr().out
    assert "(3d FE model)" in out
    k = math.pi / 0.1
    expected = math.sqrt(9.81 * k * math.tanh(k * 0.05)) / (2 * math.pi)
    first = float(out.splitlines()[-1].split()[1])
    assert first == pytest.approx(expected, rel=2e-2)
