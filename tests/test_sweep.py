"""Sweeps: every point lands in the CSV once, a crash loses nothing, dask gives the same numbers."""

import os
import signal
import subprocess
import sys
import time
from collections import OrderedDict

import numpy as np
import pytest
from units_check import assert_units_declared

import sloshtray as st
from sloshtray.control.planner import plan_maneuver
from sloshtray.control.task.spatial_plan import plan_task
from sloshtray.control.task.task import load_task
from sloshtray.errors import InputError
from sloshtray.files import read_csv_header
from sloshtray.identification.analytic import cylinder_model
from sloshtray.identification.model_json import model_to_dict, write_model
from sloshtray.sim.cli import main
from sloshtray.sim.episode.metrics import free_swing
from sloshtray.sim.episode.run import EpisodeOptions, run_episode
from sloshtray.sim.episode.setup_cache import clear_setups
from sloshtray.sim.robot.description import load_robot
from sloshtray.sim.sweep import point as sweep_point
from sloshtray.sim.sweep.grid import parse_number_list, sweep_points
from sloshtray.sim.sweep.point import (
    SIM_COLUMNS,
    SIMULATED_HOLD,
    SweepOptions,
    evaluate_point,
    open_sweep_store,
    sweep_columns,
)
from sloshtray.sim.sweep.runner import run_sweep
from sloshtray.sim.sweep.store import read_rows
from sloshtray.units import unit_of

MASSES, DURATIONS = [0.1, 0.3, 1.0], [1.2, 1.6, 2.0]


@pytest.fixture(scope="module")
def model():
    """The analytic model of the `cylinder` preset (R = 40 mm, h = 50 mm), named after it."""
    analytic = cylinder_model(0.04, 0.05, 3)
    analytic.container["source"] = "cylinder"
    return analytic


def run_grid(model, path, options=None, points=None, **kwargs):
    options = options or SweepOptions()
    points = points or sweep_points(MASSES, DURATIONS, [0.45], [0.234], ["tray"])
    record = model_to_dict(model)
    return run_sweep(record, points, open_sweep_store(path, record, options), options, **kwargs)


def by_key(rows):
    keys = [(r["tray_mass"], r["duration"], r["method"]) for r in rows]
    assert len(keys) == len(set(keys)), "a point was written twice"
    return dict(zip(keys, rows, strict=True))


def test_list_syntax():
    assert parse_number_list("0.1, 0.3,1", "--tray-mass") == [0.1, 0.3, 1.0]
    assert parse_number_list("1:2:3", "--duration") == [1.0, 1.5, 2.0]
    with pytest.raises(InputError, match=r"--duration.*'1:2'"):
        parse_number_list("1:2", "--duration")
    with pytest.raises(InputError, match=r"--tray-mass lists -1.0; its values must be positive"):
        parse_number_list("0.1,-1", "--tray-mass", positive=True)
    assert parse_number_list("-0.2,0.2", "--distance") == [-0.2, 0.2]


def test_plan_only_sweep_writes_one_row_per_point_with_the_planner_numbers(model, tmp_path):
    computed, skipped = run_grid(model, tmp_path / "s.csv", workers=2)
    rows = read_rows(tmp_path / "s.csv")
    assert (computed, skipped, len(rows)) == (9, 0, 9)
    columns = sweep_columns(3, SweepOptions())
    assert list(rows[0]) == [*columns[:5], "model", "control_modes", *columns[5:]]
    assert {r["control_modes"] for r in rows} == {"2"}
    row = by_key(rows)[("0.3", "1.6", "tray")]
    plan = plan_maneuver(
        model,
        tray_mass=0.3,
        duration=1.6,
    )
    assert float(row["tray_length_mm"]) == plan.tray_length * 1e3
    assert float(row["residual_rad_3"]) == plan.summary.residual_rad[2]
    assert row["error"] == ""


def test_interrupted_sweep_resumes_without_computing_a_point_twice(model, tmp_path):
    path = tmp_path / "s.csv"
    written = []

    def crash_after_four(row):
        written.append(row)
        if len(written) == 4:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        run_grid(model, path, on_row=crash_after_four)
    assert len(read_rows(path)) == 4
    with path.open("ab") as handle:  # a crash in the middle of a write leaves a torn line,
        handle.write("0.3,1.6,0.4,φ".encode()[:-1])  # here cut inside a character's bytes
    computed, skipped = run_grid(model, path)
    assert (computed, skipped) == (5, 4)
    resumed = by_key(read_rows(path))
    run_grid(model, tmp_path / "whole.csv")
    assert resumed == by_key(read_rows(tmp_path / "whole.csv"))
    assert run_grid(model, path) == (0, 9)


def _live_parents() -> dict[int, int]:
    """pid -> parent pid of every live process (from /proc; a zombie has died)."""
    parents = {}
    for entry in filter(str.isdigit, os.listdir("/proc")):
        try:
            stat = open(f"/proc/{entry}/stat").read()
        except OSError:
            continue
        state, parent = stat[stat.rindex(")") + 2 :].split()[:2]
        if state != "Z":
            parents[int(entry)] = int(parent)
    return parents


def _descendants(pid: int) -> set[int]:
    parents, found, frontier = _live_parents(), set(), {pid}
    while frontier:
        frontier = {child for child, parent in parents.items() if parent in frontier} - found
        found |= frontier
    return found


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="reads /proc")
def test_killed_command_line_sweep_resumes_and_leaves_no_worker(model, tmp_path, capsys):
    """A real SIGKILL of `sloshtray sweep --workers 2` while its workers compute: they die with it
    (none lives on holding the caller's pipes), then the same command again computes only the
    missing points: all points, each once."""
    write_model(model, tmp_path / "model.json")
    out = tmp_path / "s.csv"
    words = [
        "sweep", str(tmp_path / "model.json"), "--tray-mass", "0.1:1:6", "--duration", "1.2:2:6",
        "--workers", "2", "--out", str(out),
    ]  # fmt: skip
    process = subprocess.Popen(
        [sys.executable, "-m", "sloshtray", *words], stderr=subprocess.DEVNULL
    )
    deadline = time.monotonic() + 120
    while not (out.exists() and out.read_text().count("\n") > 4):  # header lines, a first row
        assert process.poll() is None and time.monotonic() < deadline
        time.sleep(0.01)
    workers = _descendants(process.pid)
    process.kill()
    assert process.wait() == -signal.SIGKILL, "the sweep ended before it was killed"
    assert len(workers) >= 3  # the forkserver and its two workers (and multiprocessing's tracker)
    deadline = time.monotonic() + 5  # measured: workers 0.1 s, the forkserver's exit 1.4 s loaded
    while workers & set(_live_parents()):
        assert time.monotonic() < deadline, "a worker outlived the killed sweep by 5 s"
        time.sleep(0.02)
    before = out.read_text().count("\n") - 4  # 3 header lines and the column names
    assert main(words) == 0
    assert f"{36 - before} computed, {before} already" in capsys.readouterr().err
    assert len(by_key(read_rows(out))) == 36


def test_dask_local_cluster_gives_identical_numbers(model, tmp_path):
    from distributed import LocalCluster

    run_grid(model, tmp_path / "local.csv")
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=False) as cluster:
        run_grid(model, tmp_path / "dask.csv", dask_address=cluster)
    assert by_key(read_rows(tmp_path / "dask.csv")) == by_key(read_rows(tmp_path / "local.csv"))


def test_point_without_tray_length_is_recorded_with_its_reason(model, tmp_path):
    points = sweep_points([1e-5, 0.3], [1.6], [0.45], [0.05], ["tray"])
    run_grid(model, tmp_path / "s.csv", points=points)
    rows = by_key(read_rows(tmp_path / "s.csv"))
    failed, solved = rows[("1e-05", "1.6", "tray")], rows[("0.3", "1.6", "tray")]
    assert failed["error"].startswith("No tray length") and failed["tray_length_mm"] == ""
    assert solved["error"] == "" and float(solved["tray_length_mm"]) > 0


def test_sim_sweep_records_the_episode_metrics(model, tmp_path):
    """2 x 2 points through MuJoCo: the episode's slosh agrees with the plan's linear prediction."""
    options = SweepOptions(sim=True)
    points = sweep_points([0.3, 1.0], [1.6, 2.0], [0.45], [0.234], ["tray"])
    run_grid(model, tmp_path / "s.csv", options=options, points=points, workers=2)
    rows = read_rows(tmp_path / "s.csv")
    assert len(rows) == 4 and all(r["error"] == "" for r in rows)
    assert assert_units_declared(tmp_path / "s.csv")["sim_max_tracking_error_mm"] == "mm"
    for row in rows:
        assert float(row["sim_max_joint_speed_ratio"]) < 1
        assert float(row["sim_max_tracking_error_mm"]) < 1
        # MuJoCo's peak elevation during the move is the plan's linear one within 10 %.
        np.testing.assert_allclose(
            float(row["sim_peak_elevation_mm"]), float(row["peak_elevation_mm"]), rtol=0.1
        )
    # A point of the sweep (on a worker that reuses its glass, arm, IK start and tray design across
    # points) equals the same episode run alone, afresh, through the public API: to the last digit.
    clear_setups()
    plan = st.plan(model, duration=2.0, tray_mass=1.0, direction=load_robot().task_direction[:2])
    short = EpisodeOptions(pose_rate=0.0, simulated_hold=SIMULATED_HOLD, checks=False)
    alone = st.run_episode(model, plan, options=short)
    row = by_key(rows)[("1.0", "2.0", "tray")]
    for column in ("residual_elevation_mm", "peak_elevation_mm", "max_tracking_error_mm"):
        assert float(row[f"sim_{column}"]) == alone.record[column], column
    # The sweep simulates SIMULATED_HOLD after the move, then the free swing: against the whole
    # residual window simulated, the residual elevation within 1.5 % (0.97 % at most over 172
    # points of all methods), the figures of the move unchanged.
    whole = st.run_episode(model, plan, options=EpisodeOptions(pose_rate=0.0)).record
    assert alone.record["sim_seconds"] == pytest.approx(2.0 + SIMULATED_HOLD, abs=1e-3)
    assert whole["sim_seconds"] > 2.0 + 3 * 2 * np.pi / model.natural_frequencies[0] - 1e-3
    np.testing.assert_allclose(
        alone.record["residual_elevation_mm"], whole["residual_elevation_mm"], rtol=0.015
    )
    for column in SIM_COLUMNS[1:-2]:
        assert alone.record[column] == whole[column], column
    # Without the checks no column reports: the reference's pose error, the embedding. The arm's
    # contacts are checked (a column): the capsules never meet on this move.
    unchecked = ("max_reference_error_mm", "embedding_rms_per_pendulum")
    assert all(alone.record[c] is None and whole[c] is not None for c in unchecked)
    assert float(row["sim_arm_contact_seconds"]) == alone.record["arm_contact_seconds"] == 0.0
    # The free swing itself: undamped, φ_0 cos ωτ + φ̇_0/ω sin ωτ from the last state.
    t, angles, rates = free_swing(model, alone.traces, 2.0 + 1.0)
    tau, omega = t - alone.traces.t[-1], model.natural_frequencies
    phi, rate = alone.traces.pendulum_angles[-1], alone.traces.pendulum_rates[-1]
    expected = phi * np.cos(omega * tau[:, None]) + rate / omega * np.sin(omega * tau[:, None])
    np.testing.assert_allclose(angles, expected, rtol=0, atol=1e-9 * np.abs(expected).max())
    assert t[0] > alone.traces.t[-1] and t[-1] >= 3.0 and rates.shape == angles.shape
    # Damped: e^(−ζωτ) (φ_0 cos ω_d τ + (φ̇_0 + ζ ω φ_0)/ω_d sin ω_d τ), ω_d = ω √(1 − ζ²).
    zeta = np.array([0.02, 0.05, 0.1])
    _, damped, _ = free_swing(model, alone.traces, 2.0 + 1.0, damping_ratios=zeta)
    omega_d, tau = omega * np.sqrt(1 - zeta**2), tau[:, None]
    expected = np.exp(-zeta * omega * tau) * (
        phi * np.cos(omega_d * tau) + (rate + zeta * omega * phi) / omega_d * np.sin(omega_d * tau)
    )
    np.testing.assert_allclose(damped, expected, rtol=0, atol=1e-6 * np.abs(expected).max())


def test_a_method_without_a_tray_runs_one_episode_for_every_tray_mass(model, tmp_path, monkeypatch):
    """ZV moves the same whatever the tray: the second mass takes the first one's episode, whose
    cells are those of its own episode run afresh."""
    episodes = []

    def counted(*args, **kwargs):
        episodes.append(args[1].tray_mass)
        return run_episode(*args, **kwargs)

    monkeypatch.setattr(sweep_point, "run_episode", counted)
    options = SweepOptions(sim=True)
    points = sweep_points([0.3, 1.0], [2.0], [0.45], [0.234], ["zv"])
    run_grid(model, tmp_path / "s.csv", options=options, points=points)
    rows = by_key(read_rows(tmp_path / "s.csv"))
    assert episodes == [0.3] and rows[("1.0", "2.0", "zv")]["error"] == ""
    monkeypatch.setattr(sweep_point, "_TRAYLESS", OrderedDict())
    fresh = evaluate_point(model_to_dict(model), points[1], options)
    assert episodes == [0.3, 1.0]
    for column in SIM_COLUMNS[:-2]:
        assert float(rows[("1.0", "2.0", "zv")][f"sim_{column}"]) == fresh[f"sim_{column}"]


def test_the_result_reads_the_file_back_and_draws_titled_heat_maps(model, tmp_path):
    """``SweepResult``: the file's text back byte for byte, its columns as floats (NaN where a point
    failed), and heat maps with a title per panel and the failed points marked and labelled."""
    from figure_checks import assert_titled_and_labelled

    from sloshtray.sim.sweep.plot import sweep_figure
    from sloshtray.sim.sweep.result import SweepResult

    points = sweep_points([1e-5, 0.3, 1.0], [1.4, 1.6], [0.45], [0.05], ["tray"])
    run_grid(model, tmp_path / "s.csv", points=points)
    result = SweepResult.read(tmp_path / "s.csv")
    assert result.to_csv() == (tmp_path / "s.csv").read_text()
    assert result.to_record() == read_rows(tmp_path / "s.csv") and len(result) == 6
    mass, length = result.column("tray_mass"), result.column("tray_length_mm")
    np.testing.assert_array_equal(np.isnan(length), mass == 1e-5)  # no tray length: the error
    assert np.array_equal(result.failed, mass == 1e-5) and result.unit("tray_mass") == "kg"
    fig = sweep_figure(result)
    assert_titled_and_labelled(fig, "Sweep: method tray, distance 450 mm")
    assert [ax.get_title() for ax in fig.axes[:3]] == [
        "residual elevation, linear check",
        "tray length L_T",
        "peak pitch",
    ]
    assert "infeasible / failed" in [line.get_label() for line in fig.axes[0].get_lines()]
    result.plot(tmp_path / "maps.png")
    assert (tmp_path / "maps.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["maps.png", "s.csv"]


def test_a_file_of_another_model_or_setting_is_refused_not_resumed(model, tmp_path):
    path = tmp_path / "s.csv"
    run_grid(model, path)
    other = cylinder_model(0.05, 0.05, 3)
    with pytest.raises(InputError, match="line 5, was written with model"):
        run_grid(other, path)
    with pytest.raises(InputError, match="control_modes = 2, this sweep has 1"):
        run_grid(model, path, options=SweepOptions(control_modes=1))


def test_a_foreign_or_damaged_file_is_refused_and_left_as_it_was(model, tmp_path):
    foreign = tmp_path / "mine.csv"
    foreign.write_text("name,value\nalpha,1\nbeta,2")
    with pytest.raises(InputError, match="other columns"):
        run_grid(model, foreign)
    assert foreign.read_text() == "name,value\nalpha,1\nbeta,2"
    path = tmp_path / "s.csv"
    run_grid(model, path)
    with path.open("a") as handle:
        handle.write("0.5,1.6\n")
    with pytest.raises(InputError, match="line 14, has 2 cells"):
        run_grid(model, path)


def test_the_file_is_headed_by_its_schema_and_a_resume_refuses_another(model, tmp_path, capsys):
    """The sweep CSV starts with the schema and version lines of every CSV (read back by
    read_csv_header); a resume of a file of another schema is refused (exit 2, one sentence, the
    file untouched), a file written before these lines existed is still resumed."""
    model_file, out = tmp_path / "m.json", tmp_path / "s.csv"
    write_model(model, model_file)
    words = ["sweep", str(model_file), "--tray-mass", "0.3", "--duration", "1.2,1.6"]
    assert main([*words, "--workers", "1", "--out", str(out)]) == 0
    lines = out.read_text().splitlines()
    head = read_csv_header(lines)
    assert (head["schema"], head["sloshtray_version"]) == ("sloshtray.sweep/2", st.__version__)
    assert head["units"]["*_mm"] == "mm" and unit_of("max_pitch", head["units"]) == "rad"
    assert lines[3].startswith("tray_mass,duration,")  # the column names after the 3 header lines
    old = tmp_path / "old.csv"  # as written before the header lines
    old.write_text("\n".join(lines[3:]) + "\n")
    assert main([*words, "--workers", "1", "--out", str(old)]) == 0
    assert "2 points: 0 computed, 2 already" in capsys.readouterr().err
    current = out.read_text()
    for schema in ("sloshtray.trajectory/1", "sloshtray.sweep/1"):
        other = current.replace("sloshtray.sweep/2", schema)
        out.write_text(other)
        assert main([*words, "--workers", "1", "--out", str(out)]) == 2
        message = capsys.readouterr().err.strip()
        assert f"schema '{schema}', not 'sloshtray.sweep/2', and cannot be resumed" in message
        assert "give another --out or remove it" in message
        assert message.count(".") <= 6 and "\n" not in message  # one sentence
        assert out.read_text() == other


def test_a_version_1_file_reads_and_plots_with_its_lengths_in_mm(model, tmp_path):
    """``sloshtray.sweep/1`` gave its lengths in m (``distance``, ``pivot_height``, ``tray_length``):
    read back, they are the current file's ``*_mm`` columns, 1000 times its cells, and the heat map
    draws it."""
    from sloshtray.sim.sweep.plot import sweep_figure
    from sloshtray.sim.sweep.result import OLD_LENGTH_COLUMNS, SweepResult

    points = sweep_points([1e-5, 0.3], [1.6], [0.45], [0.05], ["tray"])
    run_grid(model, tmp_path / "s.csv", points=points)
    current = SweepResult.read(tmp_path / "s.csv")
    in_mm = {current.columns.index(mm) for mm in OLD_LENGTH_COLUMNS.values()}
    old_names = {mm: m for m, mm in OLD_LENGTH_COLUMNS.items()}
    body = [",".join(old_names.get(c, c) for c in current.columns)]
    for row in current.cells.tolist():
        cells = [
            v if k not in in_mm or v == "" else repr(float(v) / 1e3) for k, v in enumerate(row)
        ]
        body.append(",".join(cells))
    lines = (tmp_path / "s.csv").read_text().splitlines()
    head = [line.replace("sloshtray.sweep/2", "sloshtray.sweep/1") for line in lines[:3]]
    for name, text in (("v1.csv", head + body), ("bare.csv", body)):  # with / without header lines
        (tmp_path / name).write_text("\n".join(text) + "\n")
        old = SweepResult.read(tmp_path / name)
        assert old.columns == current.columns
        for column in OLD_LENGTH_COLUMNS.values():
            np.testing.assert_allclose(old.column(column), current.column(column))
        assert np.isnan(old.column("tray_length_mm")[0]) and old.failed[0]
    np.testing.assert_allclose(old.column("distance_mm"), [450.0, 450.0])
    assert old.header == {} and SweepResult.read(tmp_path / "v1.csv").unit("distance_mm") == "mm"
    titles = [ax.get_title() for ax in sweep_figure(old).axes]
    assert "tray length L_T" in titles


def test_a_plan_beyond_the_robot_is_recorded_infeasible_with_its_reason(model, tmp_path):
    """Upright at 1.2 s is faster than the UR3e's pan joint allows (its robot-bound fastest is ~1.4 s)."""
    points = sweep_points([0.3], [1.2], [0.45], [0.234], ["upright"])
    run_grid(model, tmp_path / "s.csv", options=SweepOptions(sim=True), points=points)
    (row,) = read_rows(tmp_path / "s.csv")
    assert row["sim_feasible"] == "False"
    assert "speed limit" in row["error"] and "_joint" in row["error"]
    assert row["residual_rad_1"] != ""  # the plan's own figures are kept


def test_a_task_sweep_plans_the_task_and_resumes_on_the_same_task(model, tmp_path, capsys):
    """``sweep --task``: each row is the 3-D plan of the task at its point; a re-run computes only
    the new points; another task on the same file, --distance or --fe is refused (exit 2)."""
    model_file, task, out = tmp_path / "m.json", tmp_path / "t.toml", tmp_path / "s.csv"
    write_model(model, model_file)
    task.write_text("start = [0.3, -0.1, 0.2]\ngoal = [0.3, 0.1, 0.25]\nduration = 1.0\n")
    base = ["sweep", str(model_file), "--task", str(task), "--tray-mass", "0.3", "--workers", "1"]
    assert main([*base, "--duration", "1.0,1.2", "--out", str(out)]) == 0
    assert main([*base, "--duration", "1.0,1.2,1.4", "--out", str(out)]) == 0
    assert "3 points: 1 computed, 2 already" in capsys.readouterr().err
    rows = {r["duration"]: r for r in read_rows(out)}
    assert assert_units_declared(out)["max_deviation_mm"] == "mm"
    plan = plan_task(model, load_task(str(task)), duration=1.2).summary
    assert float(rows["1.2"]["residual_rad_3"]) == plan["residual_rad"][2]
    assert float(rows["1.2"]["max_deviation_mm"]) == plan["max_deviation_mm"]
    assert float(rows["1.2"]["distance_mm"]) == pytest.approx(np.hypot(0.2, 0.05) * 1e3, rel=1e-9)
    task.write_text("start = [0.3, -0.1, 0.2]\ngoal = [0.3, 0.1, 0.3]\nduration = 1.0\n")
    for extra in (["--out", str(out)], ["--distance", "0.3"], ["--fe"]):
        assert main([*base, "--duration", "1.0", *extra]) == 2
