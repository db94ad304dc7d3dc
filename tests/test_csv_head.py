"""The '# key: value' head of the CSVs the command line writes is read by one helper,
files.read_csv_text (the sweep file and its resume, the trajectory CSV, the joint export), whatever
the file's line ends: a file that went through a Windows editor ends its lines in \\r\\n."""

from __future__ import annotations

import numpy as np

from sloshtray.control.planner import plan_maneuver
from sloshtray.control.trajectory import read_csv
from sloshtray.files import csv_header, read_csv_text
from sloshtray.identification.analytic import cylinder_model
from sloshtray.sim.sweep.grid import INPUT_COLUMNS, SweepPoint
from sloshtray.sim.sweep.result import SweepResult
from sloshtray.sim.sweep.store import SweepStore


def _to_crlf(path) -> None:
    path.write_bytes(path.read_bytes().replace(b"\n", b"\r\n"))


def test_the_head_splits_off_whole_and_the_table_stays_as_written():
    head = csv_header("sloshtray.test/1", {"units": {"t": "s"}}, ["t"]).replace("\n", "\r\n")
    table = "t,note\r\n0.5,a\x0cb\r\n"  # a form feed in a cell is a line end to str.splitlines
    header, rest, count = read_csv_text(head + table)
    assert header["schema"] == "sloshtray.test/1" and header["units"] == {"t": "s"}
    assert count == head.count("\r\n") and rest == table
    assert read_csv_text(table) == ({}, table, 0)


POINTS = [SweepPoint(0.3, d, 0.45, 0.234, "tray") for d in (1.2, 1.6)]
COLUMNS = [*INPUT_COLUMNS, "max_pitch"]


def _crlf_sweep(path) -> None:
    """A sweep file of POINTS (max_pitch 0.1, 0.2) whose lines end in \\r\\n."""
    with SweepStore(path, COLUMNS, {"model": "abc"}) as store:
        for k, point in enumerate(POINTS):
            store.append({**point.cells(), "max_pitch": 0.1 * (k + 1)})
    _to_crlf(path)


def test_a_sweep_file_with_crlf_line_ends_is_read_and_resumed(tmp_path):
    path = tmp_path / "s.csv"
    _crlf_sweep(path)
    with SweepStore(path, COLUMNS, {"model": "abc"}) as resumed:
        assert all(resumed.is_done(p) for p in POINTS)
        assert not resumed.is_done(SweepPoint(0.3, 2.0, 0.45, 0.234, "tray"))
    result = SweepResult.read(path)
    assert result.header["schema"] == "sloshtray.sweep/2"
    assert result.column("max_pitch").tolist() == [0.1, 0.2]
    assert result.text("model").tolist() == ["abc", "abc"]


def test_a_torn_last_line_of_a_crlf_sweep_file_is_cut_off_and_no_more(tmp_path):
    path = tmp_path / "s.csv"
    _crlf_sweep(path)
    whole = path.read_bytes()
    path.write_bytes(whole + b"0.3,2.0,450")  # a crash during the next row's write
    with SweepStore(path, COLUMNS, {"model": "abc"}) as resumed:
        assert all(resumed.is_done(p) for p in POINTS)
    assert path.read_bytes() == whole
    assert SweepResult.read(path).column("max_pitch").tolist() == [0.1, 0.2]


def test_a_trajectory_csv_with_crlf_line_ends_reads_as_written(tmp_path):
    plan = plan_maneuver(cylinder_model(0.049, 0.078, 2), sample_rate=200.0, hold=0.2)
    lf, crlf = tmp_path / "lf.csv", tmp_path / "crlf.csv"
    plan.trajectory.write_csv(lf)
    plan.trajectory.write_csv(crlf)
    _to_crlf(crlf)
    a, b = read_csv(lf), read_csv(crlf)
    assert np.array_equal(a.t, b.t) and np.array_equal(a.phi, b.phi)
    assert np.allclose(b.x_P, plan.trajectory.x_P, rtol=1e-11, atol=1e-15)
