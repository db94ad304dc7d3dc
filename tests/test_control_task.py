"""Tasks in 3-D: the spatial tray plan against the straight line, isotropy, the vertical term, the
chain rule and the tilt jets against independent references, and the task file's refusals."""

import json

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.spatial.transform import Rotation

from sloshtray.control.maneuvers import design
from sloshtray.control.planner import plan_maneuver
from sloshtray.control.task import jets
from sloshtray.control.task.path import through_points
from sloshtray.control.task.spatial_plan import plan_task
from sloshtray.control.task.task import load_task, task_from_mapping
from sloshtray.control.task.task_options import task_from_arguments
from sloshtray.control.task.time_law import compose, time_law
from sloshtray.control.task.vertical_check import linear_check_with_vertical
from sloshtray.errors import InputError
from sloshtray.identification.analytic import cylinder_model
from sloshtray.identification.model_json import write_model
from sloshtray.sim import cli

RATE = 300.0  # [Hz] enough for the cylinder's third pendulum (20 samples a period)


@pytest.fixture(scope="module")
def model():
    return cylinder_model(0.04, 0.05, 3)


def _line(start, goal, duration=1.6, **extra):
    return task_from_mapping({"start": start, "goal": goal, "duration": duration, **extra})


def test_the_paper_task_is_the_straight_line_plan(model):
    """The 2-D pose (Rodrigues tilt, 2-D compensation, goal shift) reduces to large_pitch's 1-D one."""
    task = load_task("paper")
    spatial = plan_task(model, task, sample_rate=RATE, varying_g=False)
    line = plan_maneuver(model, sample_rate=RATE)
    tr = line.trajectory
    origin = spatial.trajectory.origin[0] - task.start
    assert np.abs(origin[:, 0] - tr.x_O).max() < 1e-12
    assert np.abs(origin[:, 2] - tr.container_origin()[:, 2]).max() < 1e-12
    assert np.abs(origin[:, 1]).max() == 0.0
    assert np.abs(spatial.trajectory.tilt[0, :, 0] - tr.phi).max() < 1e-12
    constant_g = np.asarray(spatial.summary["residual_rad_constant_g"])
    assert np.allclose(constant_g, line.summary.residual_rad, rtol=1e-6, atol=1e-15)
    assert spatial.summary["max_deviation_mm"] < 1e-9  # a straight line: the container stays on it


def test_a_diagonal_move_sloshes_as_the_same_move_along_x(model):
    """Axisymmetric container: slosh does not depend on the direction (x and y coupled through the
    tilt and the 2-D compensation); the container keeps on the diagonal."""
    start = np.array([0.0, 0.3, 0.25])
    along_x = plan_task(
        model, _line(start, start + np.array([0.3, 0, 0])), sample_rate=RATE
    ).summary
    d = 0.3 / np.sqrt(2)
    diagonal = plan_task(model, _line(start, start + np.array([d, d, 0])), sample_rate=RATE).summary
    assert np.allclose(diagonal["peak_rad"], along_x["peak_rad"], rtol=1e-9)
    assert np.allclose(diagonal["residual_rad"], along_x["residual_rad"], rtol=1e-6, atol=1e-13)
    assert diagonal["max_deviation_mm"] < 1e-9


def test_vertical_only_leaves_every_mode_at_rest(model):
    """0.15 m up in 0.6 s: no lateral forcing, the stiffness only scales by (g + z'')/g."""
    plan = plan_task(model, load_task("lift"), sample_rate=RATE)
    assert max(plan.summary["residual_rad"]) < 1e-6
    assert plan.summary["max_vertical_acceleration"] > 2.0  # a fast lift: ε = z''/g above 0.2


def _rest_to_rest(duration: float, r: int) -> np.polynomial.Polynomial:
    """s(t) from 0 to 1 with derivatives 1..r zero at both ends, built independently: ∫ τ^r (1−τ)^r."""
    bump = (np.polynomial.Polynomial([0, 1]) ** r * np.polynomial.Polynomial([1, -1]) ** r).integ()
    return (bump / bump(1.0))(np.polynomial.Polynomial([0, 1 / duration]))


def test_mode_1_stays_uncontrollable_under_time_varying_gravity(model):
    """M q'' + (g + z''(t))/g K q = −M e_0 x_P'': with w_1ᵀ b = 0 mode 1 stays at rest from rest
    while the tray mode swings (the tray system of N' = 1, integrated directly, with a 0.15 m lift)."""
    plan_design = design(model, "tray", 0.3, 0.234, 1)
    M, K = plan_design.tuning.system.mass, plan_design.tuning.system.stiffness
    eigenvalues, vectors = np.linalg.eig(np.linalg.solve(M[1:, 1:], K[1:, 1:]))
    modal = np.linalg.inv(vectors)  # η = V⁻¹ θ: η'' + (g + z'')/g Λ η = −V⁻¹ M⁻¹ M_θx x_P''
    mode_1 = int(np.argmin(np.abs(np.sqrt(eigenvalues.real) - model.natural_frequencies[0])))
    line = plan_maneuver(model, control_modes=1, sample_rate=500.0, hold=0.0).trajectory
    lift = _rest_to_rest(1.6, 4).deriv(2)

    def rhs(time, y):
        a = np.interp(time, line.t, line.xdd_P)
        g_scale = 1 + 0.15 * lift(time) / model.g
        qdd = np.linalg.solve(M[1:, 1:], -g_scale * K[1:, 1:] @ y[:2] - M[1:, 0] * a)
        return np.concatenate([y[2:], qdd])

    result = solve_ivp(rhs, (0, 1.6), np.zeros(4), rtol=1e-9, atol=1e-14, max_step=0.02)
    eta = np.abs(np.real(modal @ result.y[:2])).max(axis=1)
    assert eta[mode_1] < 1e-7 * eta[1 - mode_1]


def test_the_vertical_term_against_a_direct_integration(model):
    """One pendulum under f_x' with f_z' = g + z''(t): Picard on the exact check vs an ODE solver."""
    t = np.linspace(0.0, 2.0, 601)
    s = time_law(t, 1.2, 6, 4)
    pitch = np.zeros((4, t.size))
    angles, _ = linear_check_with_vertical(
        model, t, 360, 0.5 * s[2], 0.5 * s[3], pitch, model.g + 0.15 * s[2], 0.15 * s[3]
    )
    p = model.pendulums[0]
    polynomial = _rest_to_rest(1.2, 6).deriv(2)

    def rhs(time, y):
        acceleration = polynomial(time) if time < 1.2 else 0.0
        return [y[1], (0.5 * acceleration - (model.g + 0.15 * acceleration) * y[0]) / p.l]

    reference = solve_ivp(rhs, (0, 2.0), [0.0, 0.0], t_eval=t, rtol=1e-10, atol=1e-13)
    assert np.abs(angles[:, 0] - reference.y[0]).max() < 1e-6 * np.abs(reference.y[0]).max()


def test_the_cruise_time_law_rests_at_both_ends_and_cruises_between(model):
    """Cruise law: s from 0 to 1, derivatives 1..r zero at both ends, the even speed 1/(T − T_r)
    between the ramps, s the integral of ṡ (trapezoid, against the closed form); a line planned on
    it leaves the modes the tray controls (1 and 2 of 3) at rest under the time-varying g, the
    container upright does not."""
    t = np.linspace(0.0, 2.0, 40001)
    s = time_law(t, 2.0, 6, 8, ramp=0.25)
    assert s[0, 0] == 0.0 and s[0, -1] == pytest.approx(1.0, abs=1e-14)
    assert np.abs(s[1:7][:, [0, -1]]).max() == 0.0
    assert np.allclose(s[1, (t > 0.5) & (t < 1.5)], 1.0 / 1.5, rtol=1e-14)
    integral = np.concatenate([[0.0], np.cumsum(0.5 * (s[1, 1:] + s[1, :-1]) * np.diff(t))])
    assert np.abs(integral - s[0]).max() < 1e-8
    task = _line([0.0, 0.3, 0.25], [0.3, 0.3, 0.25], ramp=0.25)
    tray = plan_task(model, task, sample_rate=RATE).summary
    upright = plan_task(model, task, method="upright", sample_rate=RATE).summary
    assert max(tray["residual_rad"][:2]) < 1e-6 < 1e-3 < max(upright["residual_rad"][:2])


def test_chain_rule_against_polynomial_composition():
    """Faà di Bruno on c(s(t)) against numpy's exact polynomial composition."""
    c = np.polynomial.Polynomial([0.1, -0.4, 0.7, 0.3])
    s = np.polynomial.Polynomial([0.0, 0.2, 0.5, -0.1, 0.05])
    t = np.linspace(0.0, 1.0, 7)
    inner = np.array([s.deriv(k)(t) if k else s(t) for k in range(8)])
    outer = np.array([c.deriv(k)(inner[0]) if k else c(inner[0]) for k in range(8)])[..., None]
    composed = c(s)
    expected = np.array([composed.deriv(k)(t) if k else composed(t) for k in range(8)])
    assert np.allclose(compose(outer, inner)[..., 0], expected, rtol=1e-12, atol=1e-12)


def test_tilt_rotation_and_its_rates():
    """The Rodrigues jet against scipy's rotation vector and finite differences."""
    t = np.linspace(0.0, 1.0, 5)
    tilt_x = np.array([0.3 * np.sin(t), 0.3 * np.cos(t), -0.3 * np.sin(t), -0.3 * np.cos(t)])
    tilt_y = np.array([0.2 * t**2, 0.4 * t, 0.4 + 0 * t, 0 * t])
    rotation = jets.tilt_rotation(tilt_x, tilt_y)
    vectors = np.column_stack([-tilt_y[0], tilt_x[0], np.zeros_like(t)])
    assert np.allclose(rotation[0], Rotation.from_rotvec(vectors).as_matrix(), atol=1e-14)
    h = 1e-5

    def at(time):
        v = np.array([[-0.2 * time**2, 0.3 * np.sin(time), 0.0]])
        return Rotation.from_rotvec(v).as_matrix()[0]

    rate = (at(t[2] + h) - at(t[2] - h)) / (2 * h)
    assert np.allclose(rotation[1, 2], rate, atol=1e-9)
    second = (at(t[2] + h) - 2 * at(t[2]) + at(t[2] - h)) / h**2
    assert np.allclose(rotation[2, 2], second, atol=1e-5)


def test_a_climbing_task_ends_at_rest_on_its_goal(model):
    """Rest to rest: on a climbing path (z̈ tan φ makes the horizontal acceleration uneven about the
    middle of the move) the container still ends on its goal with zero velocity and acceleration."""
    task = _line([0.30, -0.225, 0.20], [0.30, 0.225, 0.30], duration=2.0)
    trajectory = plan_task(model, task, sample_rate=RATE).trajectory
    end = round(task.duration * RATE)
    np.testing.assert_allclose(trajectory.origin[0, end], task.goal, atol=1e-9)
    assert np.abs(trajectory.origin[1, end:]).max() < 1e-9  # [m/s]
    assert np.abs(trajectory.origin[2, end:]).max() < 1e-6  # [m/s^2]


def test_via_point_and_deviation_of_an_l_path(model):
    task = load_task("l-path")
    assert np.allclose(
        through_points(np.vstack([task.start, task.via, task.goal])).points[1], task.via[0]
    )
    summary = plan_task(model, task, sample_rate=RATE).summary
    via, deviation = summary["via_deviation_mm"][0], summary["max_deviation_mm"]
    assert 0 < via <= deviation + 1e-3 and deviation <= summary["tolerance_mm"]
    upright = plan_task(model, task, method="upright", sample_rate=RATE).summary
    assert upright["max_deviation_mm"] < 1e-4  # upright, the container is the flat-output curve
    assert summary["residual_elevation_mm"] < upright["residual_elevation_mm"] / 10


def _csv(tmp_path, text):
    path = tmp_path / "path.csv"
    path.write_text(text)
    return {"path": str(path), "duration": 2.0}


@pytest.mark.parametrize(
    ("fields", "words"),
    [
        ({"start": [0, 0, float("nan")], "goal": [0.1, 0, 0], "duration": 1.0}, "'start'"),
        ({"start": [0, 0, 0], "goal": [0.3, 0, 0], "via": [[0, 0, 0]], "duration": 1}, "repeats"),
        (
            {"start": [0, 0, 0], "goal": [0.0, 0.01, 0], "via": [[0.3, 0, 0]], "duration": 1},
            "doubles back",
        ),
        ({"start": [0, 0, 0], "goal": [0.3, 0, 0], "duration": -1.0}, "'duration'"),
        ({"start": [0, 0, 0], "goal": [0.3, 0, 0]}, "exactly one of"),
        (
            {"start": [0, 0, 0], "goal": [0.3, 0, 0], "duration": 1, "speed": 2},
            "unknown field 'speed'",
        ),
        ({"start": [0, 0, 0], "goal": [0.3, 0, 0], "duration": 1, "yaw": [0, 1e300]}, "'yaw'"),
        ({"start": [0, 0, 0], "goal": [0.3, 0, 0], "duration": 1, "yaw": ["a", 1]}, "'yaw'"),
        ({"start": [0, 0, 0], "goal": [0.3, 0, 0], "duration": 1, "ramp": 0.7}, "'ramp'"),
    ],
)
def test_bad_task_fields(fields, words):
    with pytest.raises(InputError, match=words):
        task_from_mapping(fields)


@pytest.mark.parametrize(
    ("text", "words"),
    [
        ("t,x,y,z\n0,0,0,0\n1,nan,0,0\n", "NaN"),
        ("t,x,y,z\n0,0,0,0\n", "at least two"),
        ("0,0,0,0\n1,0.1,0,0\n1,0.2,0,0\n", "does not increase"),
    ],
)
def test_bad_path_files(tmp_path, text, words):
    with pytest.raises(InputError, match=words):
        task_from_mapping(_csv(tmp_path, text), folder=tmp_path)


def test_task_and_path_files_that_are_not_utf8_are_one_sentence(tmp_path):
    (tmp_path / "t.toml").write_bytes(b"\xff\xfe duration = 1")
    with pytest.raises(InputError, match="not valid TOML"):
        load_task(str(tmp_path / "t.toml"))
    (tmp_path / "p.csv").write_bytes(b"t,x,y,z\n0,0,0,0\n1,\xff,0,0\n")
    with pytest.raises(InputError, match="not UTF-8"):
        task_from_mapping({"path": "p.csv", "duration": 2.0}, folder=tmp_path)


def test_too_short_for_the_tolerance(model):
    task = task_from_mapping(
        {
            "start": [0, 0.3, 0.25],
            "via": [[0.2, 0.3, 0.25]],
            "goal": [0.2, 0.5, 0.25],
            "duration": 1.2,
        }
    )
    with pytest.raises(InputError, match="too short for the tolerance"):
        plan_task(model, task, sample_rate=RATE)


def test_plan_command_with_a_task(tmp_path, capsys):
    """``plan MODEL --task``: the files, the printed figures; a goal out of the UR3e's reach exits 2,
    no file, and is planned for the UR10e (--robot)."""
    model_file = tmp_path / "cylinder.json"
    write_model(cylinder_model(0.04, 0.05, 3), model_file)
    out, record = tmp_path / "task.csv", tmp_path / "task.json"
    base = ["plan", str(model_file), "--sample-rate", "300"]
    assert cli.main([*base, "--task", "martini", "--out", str(out), "--json", str(record)]) == 0
    summary = json.loads(record.read_text())
    assert summary["task"] == "martini" and summary["turn"] == pytest.approx(1.5708)
    lines = out.read_text().splitlines()
    assert lines[0] == '# schema: "sloshtray.task-trajectory/1"'
    table = np.loadtxt([line for line in lines if not line.startswith("#")][1:], delimiter=",")
    assert summary["schema"] == "sloshtray.task-plan/1"
    assert np.allclose(table[-1, 1:4], [0.30, 0.225, 0.30], atol=1e-9)
    assert "deviation" in capsys.readouterr().out
    bad = tmp_path / "bad.json"
    far = ["--start=0.9,0.3,0.25", "--goal", "0.5,0.3,0.25", "--json", str(bad)]
    assert cli.main([*base, *far]) == 2
    assert "out of the UR3e's reach" in capsys.readouterr().err
    assert not bad.exists()
    assert cli.main([*base, *far, "--robot", "ur10e"]) == 0  # 0.95 m: in the UR10e's reach
    assert bad.exists()


def test_an_explicit_duration_overrides_the_task_files(tmp_path):
    """``--duration`` given beats the task file's (plan and episode); not given, the file's holds."""
    model_file = tmp_path / "cylinder.json"
    write_model(cylinder_model(0.04, 0.05, 3), model_file)
    base = ["plan", str(model_file), "--sample-rate", "300", "--no-robot-limits", "--task", "lift"]
    for extra, expected in (([], 0.6), (["--duration", "0.8"], 0.8)):
        record = tmp_path / f"lift{len(extra)}.json"
        assert cli.main([*base, *extra, "--json", str(record)]) == 0
        assert json.loads(record.read_text())["duration"] == pytest.approx(expected)
    parser = cli.build_parser("episode")
    args = parser.parse_args(["episode", "martini", "--task", "martini", "--duration", "1.5"])
    assert task_from_arguments(args).duration == 1.5
    assert (
        task_from_arguments(parser.parse_args(["episode", "martini", "--task", "martini"])).duration
        == 2.0
    )
    with pytest.raises(InputError, match="not both"):
        task_from_arguments(
            parser.parse_args(["episode", "martini", "--task", "lift", "--start=0,0.3,0.2"])
        )
    cruise = ["episode", "martini", "--task", "martini", "--ramp"]
    assert task_from_arguments(parser.parse_args([*cruise, "0.25"])).ramp == 0.25
    with pytest.raises(InputError, match="--ramp must be a fraction"):
        task_from_arguments(parser.parse_args([*cruise, "0.7"]))


@pytest.mark.parametrize(
    ("text", "words"),
    [
        ("start = [0, 0.3, nan]\ngoal = [0.1, 0.3, 0.25]\nduration = 1.0", "'start'"),
        (
            "start = [0, 0.3, 0.25]\nvia = [[0, 0.3, 0.25]]\ngoal = [0.2, 0.3, 0.25]\nduration = 1",
            "repeats",
        ),
        (
            "start = [0, 0.3, 0.25]\nvia = [[0.3, 0.3, 0.25]]\ngoal = [0, 0.31, 0.25]\nduration = 1",
            "doubles back",
        ),
        ('path = "p.csv"\nduration = 2.0', "NaN"),
        (
            "start = [0, 0.3, 0.25]\nvia = [[0.2, 0.3, 0.25]]\ngoal = [0.2, 0.5, 0.25]\nduration = 1.2",
            "too short for the tolerance",
        ),
        ("start = [0, 0.3, 0.25]\ngoal = [0.2, 0.3, 0.25]\nduration = 1.0\nramp = 0", "'ramp'"),
    ],
)
def test_bad_task_files_exit_2_with_one_sentence_and_no_file(tmp_path, capsys, text, words):
    model_file, task, record = tmp_path / "m.json", tmp_path / "t.toml", tmp_path / "out.json"
    write_model(cylinder_model(0.04, 0.05, 3), model_file)
    (tmp_path / "p.csv").write_text("t,x,y,z\n0,0,0.3,0.25\n1,nan,0.3,0.25\n2,0.2,0.3,0.25\n")
    task.write_text(text + "\n")
    argv = [
        "plan",
        str(model_file),
        "--task",
        str(task),
        "--no-robot-limits",
        "--json",
        str(record),
    ]
    assert cli.main([*argv, "--sample-rate", "300"]) == 2
    err = capsys.readouterr().err
    assert words in err and err.count("\n") == 1 and not record.exists()
