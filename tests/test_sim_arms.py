"""The Martini tray move on every bundled arm, through the API and the command line (real MuJoCo, mink).

Per arm (the UR3e's episode is in test_sim_episode.py): the paper's move (0.45 m in 1.6 s) on the
arm's default task line leaves a MuJoCo residual below 0.05 mm (issue 14), within the arm's speed and
torque limits, and the spline IK meets its bound (1e-8 m, 1e-7 rad at every control sample) without
falling back to full-rate mink, the redundant Panda included. ``sweep --sim --robot`` runs the same
episode (its row equals the API's) and ``sloshtray export`` writes CSV, JSON and URScript whose joints,
put through the published DH forward kinematics (not MuJoCo), carry the flange along the task line.
"""

from __future__ import annotations

import ast
import re
from pathlib import Path

import numpy as np
import pytest

from sloshtray.control.planner import plan_maneuver
from sloshtray.identification.geometry.container import load_container
from sloshtray.identification.model_source import load_model
from sloshtray.sim.cli import main
from sloshtray.sim.episode.run import EpisodeOptions, EpisodeResult, run_episode
from sloshtray.sim.robot import dh, spline_ik
from sloshtray.sim.robot.description import load_robot
from sloshtray.sim.robot.joint_export import read_export
from sloshtray.sim.robot.spline_ik import SplineBound
from sloshtray.sim.sweep.store import read_rows

ARMS = ("ur5e", "ur10e", "panda")


@pytest.fixture(scope="module")
def martini():
    return load_model("martini"), load_container("martini")


@pytest.fixture(scope="module")
def episodes(martini) -> dict[str, EpisodeResult]:
    """Each arm's Martini tray episode, run once for the module (the IK without a fallback)."""
    return {}


def _episode(martini, episodes: dict[str, EpisodeResult], name: str, monkeypatch) -> EpisodeResult:
    if name not in episodes:

        def no_fallback(*args, **kwargs):
            raise AssertionError(f"the spline IK missed its bound on the {name}")

        monkeypatch.setattr(spline_ik, "track_tool_trajectory", no_fallback)
        model, container = martini
        robot = load_robot(name)
        plan = plan_maneuver(model, method="tray", direction=robot.task_direction[:2])
        episodes[name] = run_episode(
            model, plan, container.rim_profile(), options=EpisodeOptions(pose_rate=0.0), robot=robot
        )
    return episodes[name]


@pytest.mark.parametrize("name", ARMS)
def test_martini_tray_move_on_each_arm(martini, episodes, name: str, monkeypatch) -> None:
    result = _episode(martini, episodes, name, monkeypatch)
    metrics, joints = result.metrics, result.joint_trajectory
    assert metrics.residual_elevation_mm < 0.05
    assert metrics.max_joint_speed_ratio < 1 and metrics.max_torque_ratio < 1
    assert metrics.max_tracking_error_mm < 0.1
    assert metrics.arm_contact_seconds == 0.0  # no self-collision, no link on the table
    bound = SplineBound()
    assert joints.max_position_error <= bound.position
    assert joints.max_orientation_error <= bound.orientation


def test_sim_sweep_on_the_panda_runs_the_episode_of_its_task_line(
    martini, episodes, tmp_path: Path, monkeypatch
) -> None:
    """Two points; the 1.6 s one is the API's Panda episode (same line, same figures)."""
    expected = _episode(martini, episodes, "panda", monkeypatch).record
    out = tmp_path / "panda.csv"
    argv = ["sweep", "martini", "--sim", "--robot", "panda", "--tray-mass", "0.3"]
    argv += ["--duration", "1.6,2.0", "--workers", "1", "--out", str(out)]
    assert main(argv) == 0
    rows = {float(r["duration"]): r for r in read_rows(out)}  # after its header lines
    assert sorted(rows) == [1.6, 2.0] and all(r["error"] == "" for r in rows.values())
    assert all(r["robot"] == "panda" for r in rows.values())
    for key in ("max_joint_speed_ratio", "max_torque_ratio"):
        assert float(rows[1.6][f"sim_{key}"]) == pytest.approx(expected[key], rel=1e-9)
    # The sweep simulates 0.1 s of the residual window, then the free swing (README, sweeps).
    residual = float(rows[1.6]["sim_residual_elevation_mm"])
    assert residual == pytest.approx(expected["residual_elevation_mm"], rel=0.015)
    # A slower move on the same line: slower joints, and the liquid still at rest.
    slow = rows[2.0]
    assert float(slow["sim_max_joint_speed_ratio"]) < expected["max_joint_speed_ratio"]
    assert float(slow["sim_residual_elevation_mm"]) < 0.05


def test_an_arm_pressed_onto_the_table_fails_the_episode(capsys) -> None:
    """The glass 0.1 m below the table top puts the UR3e's wrist on the table: its collision
    capsules meet the tabletop, which the episode reports (exit 3, one sentence)."""
    argv = [
        "episode",
        "martini",
        "--start=-0.1,0.30,-0.1",
        "--distance",
        "0.05",
        "--duration",
        "0.5",
    ]
    assert main(argv) == 3
    assert "the UR3e touched itself or the table for" in capsys.readouterr().err


@pytest.fixture(scope="module")
def exported(tmp_path_factory) -> Path:
    """``sloshtray export`` of 0.2 m in 1 s on the UR3e: move.csv with m.script, and move.json."""
    folder = tmp_path_factory.mktemp("export")
    task = ["--distance", "0.2", "--duration", "1"]
    csv_file, script = folder / "move.csv", folder / "m.script"
    assert main(["export", "martini", str(csv_file), *task, "--urscript", str(script)]) == 0
    assert main(["export", "martini", str(folder / "move.json"), *task]) == 0
    return folder


def test_export_command_writes_files_that_move_the_flange_along_the_line(exported: Path) -> None:
    """The CSV and the JSON read back alike, start at home and at rest, and the published forward
    kinematics moves the flange by the move's 0.2 m along the task direction (at rest at both ends
    of the move the glass hangs upright: flange and container move alike); the URScript streams
    one servoj per sample."""
    robot = load_robot("ur3e")
    csv_file, json_file = exported / "move.csv", exported / "move.json"
    script = exported / "m.script"
    back, document = read_export(csv_file), read_export(json_file)
    assert back.robot_name == document.robot_name == "ur3e" and back.joints == robot.joints
    for name in ("t", "q", "qd", "qdd"):
        np.testing.assert_allclose(getattr(document, name), getattr(back, name), atol=1e-9)
    np.testing.assert_allclose(back.q[0], robot.home, atol=1e-12)
    assert np.abs(back.qd[[0, -1]]).max() < 1e-6
    start = round(back.approach_seconds / back.sample_period)
    end = start + round(1.0 / back.sample_period)
    assert robot.dh is not None
    flange = [dh.forward_kinematics(robot.dh, back.q[k])[:3, 3] for k in (start, end)]
    np.testing.assert_allclose(flange[1] - flange[0], 0.2 * robot.task_direction, atol=1e-7)
    lines = script.read_text().splitlines()
    servo = [line for line in lines if line.startswith("  servoj(")]
    assert len(servo) == back.t.size and lines[-1] == "sloshtray_trajectory()"
    first = np.array(servo[0][len("  servoj([") :].split("]")[0].split(", "), float)
    np.testing.assert_allclose(first, back.q[0], atol=1e-9)


def _readme_ur_rtde_snippet() -> str:
    readme = (Path(__file__).resolve().parents[1] / "README.md").read_text(encoding="utf-8")
    start = readme.index("```python\n", readme.index("Playing the CSV with `ur_rtde`")) + 10
    return readme[start : readme.index("```\n", start)]


def _accepts(function: object, positional: int) -> bool:
    """Whether one of a pybind11 method's signatures (its docstring) takes ``positional`` arguments
    after self."""
    signatures = re.findall(r"^(?:\d+\. )?\w+\(self: [^,)]+(.*)\) ->", function.__doc__, re.M)
    for signature in signatures:
        parameters = [p for p in re.split(r",\s*(?![^\[]*\])", signature) if p.strip()]
        required = sum("=" not in p for p in parameters)
        if required <= positional <= len(parameters):
            return True
    return False


def test_readme_ur_rtde_example_matches_the_api_and_reads_an_export(exported: Path, monkeypatch):
    """Every ``arm.<method>(...)`` of the README's example exists in ur_rtde's RTDEControlInterface
    and takes its arguments (no arm is reachable: the interface is not constructed); its reading
    part, run on an exported CSV, gives the file's joint positions."""
    rtde_control = pytest.importorskip("rtde_control")
    snippet = _readme_ur_rtde_snippet()
    tree = ast.parse(snippet)
    calls = [
        node
        for node in ast.walk(tree)
        if isinstance(node, ast.Call)
        and isinstance(node.func, ast.Attribute)
        and isinstance(node.func.value, ast.Name)
        and node.func.value.id in ("arm", "rtde_control")
    ]
    interface = rtde_control.RTDEControlInterface
    used = {call.func.attr for call in calls}
    assert {"moveJ", "servoJ", "initPeriod", "waitPeriod", "servoStop", "stopScript"} <= used
    for call in calls:
        method = interface.__init__ if call.func.attr == "RTDEControlInterface" else None
        method = method or getattr(interface, call.func.attr)
        assert _accepts(method, len(call.args)), ast.unparse(call)
    monkeypatch.chdir(exported)
    reading = snippet[: snippet.index("arm = ")].replace("import rtde_control\n", "")
    namespace: dict = {}
    exec(reading, namespace)
    np.testing.assert_allclose(namespace["joints"], read_export("move.csv").q, atol=0)
