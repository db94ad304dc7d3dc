"""Outputs: a full disk, special files, symlinks, colliding outputs, plot formats (issue 16, 1-4).

Real files throughout: a 64 KiB tmpfs as a full disk where the machine lets us mount one (root),
/dev/full (ENOSPC on every write) everywhere, a real FIFO and a real symlink.
"""

import contextlib
import json
import os
import stat
import subprocess
import threading

import pytest

from sloshtray.files import atomic_output, published_together, write_json
from sloshtray.identification.analytic import cylinder_model
from sloshtray.identification.model_json import write_model
from sloshtray.sim.cli import main


@pytest.fixture(scope="module")
def model_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("model") / "cylinder.json"
    write_model(cylinder_model(0.04, 0.05, 3), path)
    return path


@pytest.fixture
def full_disk(tmp_path):
    """A 64 KiB tmpfs (the trajectory CSV of a plan is ~300 KB), unmounted afterwards."""
    mount = tmp_path / "small"
    mount.mkdir()
    done = subprocess.run(
        ["mount", "-t", "tmpfs", "-o", "size=64k", "tmpfs", str(mount)], capture_output=True
    )
    if done.returncode != 0:
        pytest.skip("cannot mount a tmpfs here (not root); /dev/full covers ENOSPC")
    yield mount
    subprocess.run(["umount", str(mount)], check=True)


def _one_sentence(capsys) -> str:
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "Traceback" not in err[0], err
    return err[0]


def test_a_full_disk_is_one_sentence_naming_the_file_and_leaves_nothing(
    model_file, full_disk, capsys
):
    out = full_disk / "trajectory.csv"
    assert main(["plan", str(model_file), "--out", str(out)]) == 2
    message = _one_sentence(capsys)
    assert str(out) in message and "No space left on device" in message
    assert os.listdir(full_disk) == []  # no partial file, no hidden temporary


def test_dev_full_is_written_in_place_and_its_enospc_is_a_sentence(model_file, tmp_path, capsys):
    csv = tmp_path / "trajectory.csv"
    code = main(["plan", str(model_file), "--out", str(csv), "--json", "/dev/full"])
    assert code == 2
    assert "/dev/full" in _one_sentence(capsys)
    assert stat.S_ISCHR(os.stat("/dev/full").st_mode)
    assert os.listdir(tmp_path) == []  # the CSV, finished first, is not published either


@pytest.mark.parametrize(
    "name", ["a" * 300 + ".json", "/proc/sloshtray.json", "/proc/self/nonexistent/x.json"]
)
def test_unwritable_paths_are_one_sentence(model_file, name, capsys):
    assert main(["plan", str(model_file), "--json", name]) == 2
    assert name[:40] in _one_sentence(capsys)


def test_a_fifo_is_written_in_place(model_file, tmp_path, capsys):
    fifo = tmp_path / "pipe"
    os.mkfifo(fifo)
    received = []
    reader = threading.Thread(target=lambda: received.append(fifo.read_text()))
    reader.start()
    assert main(["plan", str(model_file), "--json", str(fifo)]) == 0
    reader.join(timeout=30)
    assert stat.S_ISFIFO(os.stat(fifo).st_mode)
    assert '"method": "tray"' in received[0]
    assert sorted(os.listdir(tmp_path)) == ["pipe"]


def test_dev_null_stays_a_device():
    before = os.stat("/dev/null")
    with atomic_output("/dev/null") as handle:
        handle.write("discarded")
    after = os.stat("/dev/null")
    assert stat.S_ISCHR(after.st_mode) and after.st_rdev == before.st_rdev


def test_a_symlink_is_followed(tmp_path):
    target = tmp_path / "real" / "record.json"
    target.parent.mkdir()
    target.write_text("old")
    link = tmp_path / "link.json"
    link.symlink_to(target)
    write_json(link, {"a": 1}, schema="test/1")
    assert link.is_symlink() and os.readlink(link) == str(target)
    assert json.loads(target.read_text())["a"] == 1


def test_nan_in_a_json_result_is_refused_naming_the_field(tmp_path):
    from sloshtray.errors import SloshtrayError

    with pytest.raises(SloshtrayError, match=r"'traces\[1\]\.peak'"):
        write_json(
            tmp_path / "r.json", {"traces": [{"peak": 1.0}, {"peak": float("nan")}]}, schema="t/1"
        )
    assert os.listdir(tmp_path) == []


def test_a_replay_never_prints_nan_and_exits_0(tmp_path, capsys):
    from sloshtray.resources import asset_path

    stem = "RD_2D_0.3m_6.8s_720deg"
    trajectory = asset_path("data", "antisloshing", "traces", f"{stem}_trajectory.csv")
    # It printed 'peak predicted nan mm' and exited 0 (no --json to refuse the NaN).
    assert main(["replay", str(trajectory), "--tracked-point-height", "1e308"]) == 2
    assert "--tracked-point-height must lie within ±1000 m" in _one_sentence(capsys)
    height = tmp_path / f"{stem}_height.csv"  # finite, absurd: the comparison overflowed to NaN
    height.write_text("t_s,height_mm\n0,1e308\n1,1e308\n2,-1e308\n")
    assert main(["replay", str(trajectory), "--height", str(height)]) == 2
    captured = capsys.readouterr()
    assert (
        captured.out == ""
        and "the height must lie within ±1000 m, not 1e+308 mm at line 2." in captured.err
    )


def test_outputs_published_together_appear_only_when_the_block_succeeds(tmp_path):
    with contextlib.suppress(RuntimeError), published_together():
        with atomic_output(tmp_path / "first.txt") as handle:
            handle.write("finished")
        raise RuntimeError("the second output failed")
    assert os.listdir(tmp_path) == []
    with published_together():
        with atomic_output(tmp_path / "first.txt") as handle:
            handle.write("finished")
        (held,) = os.listdir(tmp_path)
        assert held.startswith(".first.")  # held back
    assert os.listdir(tmp_path) == ["first.txt"]


@pytest.mark.parametrize(
    "outputs",
    [
        ["--json", "{tmp}/x", "--out", "{tmp}/x"],
        ["--json", "{tmp}/x", "--plot", "{tmp}/sub/../x"],
        ["--json", "{model}"],
        ["--out", "{link}"],
    ],
)
def test_colliding_outputs_are_refused_before_any_work(model_file, tmp_path, outputs, capsys):
    link = tmp_path / "model-link.json"
    link.symlink_to(model_file)
    (tmp_path / "sub").mkdir()
    before = model_file.read_bytes()
    words = [w.format(tmp=tmp_path, model=model_file, link=link) for w in outputs]
    assert main(["plan", str(model_file), *words]) == 2
    message = _one_sentence(capsys)
    assert "both name" in message or "is the input MODEL" in message
    assert model_file.read_bytes() == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["model-link.json", "sub"]


@pytest.mark.parametrize("plot", ["tf", "f.xyz"])
def test_plot_formats_are_checked_before_any_work(model_file, tmp_path, plot, capsys):
    summary = tmp_path / "plan.json"
    code = main(["plan", str(model_file), "--json", str(summary), "--plot", str(tmp_path / plot)])
    assert code == 2
    message = _one_sentence(capsys)
    assert "png" in message and "svg" in message and "pdf" in message
    assert os.listdir(tmp_path) == []
