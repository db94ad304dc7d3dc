"""The user's main job, end to end: ``sloshtray episode martini --rrd FILE --json FILE`` (and live).

The .rrd is read back with rerun's own reader (``rerun.chunk.RrdReader``) and checked with the
``rerun rrd verify`` command that ships with rerun-sdk: entities, time line and sample counts.
"""

from __future__ import annotations

import collections
import contextlib
import json
import os
import shutil
import signal
import socket
import subprocess
import sys
import time

import pytest
import rerun as rr

from sloshtray.identification.model_source import load_model
from sloshtray.sim.cli import main
from sloshtray.sim.recording.live import serve
from sloshtray.sim.robot.description import load_robot

JOINT_NAMES = load_robot().joints

PHYSICS_RATE = 1000.0
POSE_RATE = 50.0


# rerun-sdk installs its CLI beside the interpreter, whether or not that folder is on PATH.
RERUN = shutil.which("rerun", path=os.path.dirname(sys.executable)) or shutil.which("rerun")


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    """One CLI run of the default task on the Martini glass with both outputs, streamed live too
    (--connect) to a rerun gRPC server this test hosts: the file is the same with it. With rerun's
    CLI, the server is ``rerun --save``, which keeps what the live stream sent (``live``)."""
    folder = tmp_path_factory.mktemp("episode")
    rrd, record, live = folder / "martini.rrd", folder / "martini.json", folder / "live.rrd"
    port = _free_port()
    if RERUN is None:
        server = rr.RecordingStream("sloshtray-test-viewer")
        url = serve(server, grpc_port=port)
    else:  # rerun's launcher runs the viewer binary as its child: one process group for both
        saving = [RERUN, "--port", str(port), "--save", str(live)]
        viewer = subprocess.Popen(
            saving,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
            start_new_session=True,
            preexec_fn=_default_interrupt,  # a pytest-xdist worker ignores SIGINT, its child too
        )
        url = f"rerun+http://127.0.0.1:{port}/proxy"
    words = ["episode", "martini", "--rrd", str(rrd), "--json", str(record), "--connect", url]
    try:
        if RERUN is not None:
            _wait_for_listener(port)
        status = main(words)
    finally:
        if RERUN is None:
            server.disconnect()
        else:
            _stop(viewer)
    return status, rrd, json.loads(record.read_text()), live if RERUN else None


def _default_interrupt() -> None:
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def _stop(viewer: subprocess.Popen) -> None:
    """Ctrl-C to the viewer's process group (its file closed), waited for; killed after 60 s."""
    with contextlib.suppress(ProcessLookupError):
        os.killpg(viewer.pid, signal.SIGINT)
        for _ in range(600):
            viewer.poll()  # reaped, so that only the living count
            os.killpg(viewer.pid, 0)  # ProcessLookupError once every process of it is gone
            time.sleep(0.1)
        os.killpg(viewer.pid, signal.SIGKILL)


def _wait_for_listener(port: int) -> None:
    for _ in range(200):
        try:
            socket.create_connection(("127.0.0.1", port), timeout=0.1).close()
            return
        except OSError:
            time.sleep(0.05)
    raise RuntimeError(f"rerun --save did not listen on port {port}")


def _free_port() -> int:
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return probe.getsockname()[1]


@pytest.fixture(scope="module")
def chunks(run):
    return _chunks(run[1])


def _chunks(rrd):
    reader = rr.chunk.RrdReader(rrd)
    rows: collections.Counter[str] = collections.Counter()
    static: set[str] = set()
    timelines: set[str] = set()
    for chunk in reader.stream():
        if chunk.is_static:
            static.add(chunk.entity_path)
        else:
            rows[chunk.entity_path] += chunk.num_rows
            timelines.update(chunk.timeline_names)
    return reader, rows, static, timelines


def test_command_succeeds_and_writes_the_flat_record(run):
    status, rrd, record, _ = run
    assert status == 0 and rrd.stat().st_size > 0
    for key in (
        "residual_elevation_mm",
        "peak_elevation_mm",
        "residual_rad",
        "peak_rad",
        "max_pitch",
        "max_tracking_error_mm",
        "max_orientation_error_mrad",
        "max_joint_speed_ratio",
        "duration",
        "distance",
        "tray_mass",
        "method",
        "sim_seconds",
        "wall_seconds",
        "real_time_factor",
        "embedding_rms",
    ):
        assert key in record, key
    assert (record["method"], record["distance"], record["duration"]) == ("tray", 0.45, 1.6)
    assert all(not isinstance(v, dict) for k, v in record.items() if k != "units")  # flat metrics
    assert record["units"]["*_mm"] == "mm"  # the head states their units
    assert not list(rrd.parent.glob("*.part*")), "a temporary file was left behind"


def test_every_trace_has_one_sample_per_physics_step(run, chunks):
    _, _, record, _ = run
    _, rows, _, timelines = chunks
    samples = round(record["sim_seconds"] * PHYSICS_RATE) + 1
    expected = [
        f"/joints/{kind}/{name}" for kind in ("commanded", "actual") for name in JOINT_NAMES
    ]
    n = load_model("martini").n_pendulums
    expected += [f"/slosh/phi_{i}" for i in range(1, n + 1)]
    expected += ["/slosh/elevation/0", "/slosh/elevation/1"]
    expected += [f"/forces/{kind}/{axis}" for kind in ("force", "torque") for axis in "xyz"]
    expected += ["/tracking/position_mm", "/tracking/orientation_mrad"]
    for entity in expected:
        assert rows[entity] == samples, entity
    assert timelines == {"time"}


def test_the_3d_scene_has_robot_glass_pendulums_and_paths(run, chunks):
    _, _, record, _ = run
    reader, rows, static, _ = chunks
    poses = round(record["sim_seconds"] * POSE_RATE) + 1
    moving = ["shoulder_link", "upper_arm_link", "forearm_link", "wrist_1_link", "wrist_2_link"]
    moving += ["wrist_3_link", "glass-glass"]
    moving += [*(f"glass-pendulum_{i}" for i in (1, 2, 3)), "glass-glass/free_surface"]
    for body in moving:
        assert abs(rows[f"/world/bodies/{body}"] - poses) <= 1, body
    assert "/world/bodies/base" in static  # welded to the world: one static pose
    assert {"/world/paths/planned", "/world/paths/actual"} <= static
    assert any(path.startswith("/world/bodies/glass-glass/geom_") for path in static)
    assert "/world/bodies/glass-glass/free_surface/disk" in static
    assert len(reader.blueprints()) == 1


@pytest.mark.skipif(RERUN is None, reason="rerun-sdk's CLI is not installed beside python")
def test_rerun_verifies_the_file(run):
    _, rrd, _, _ = run
    result = subprocess.run([RERUN, "rrd", "verify", str(rrd)], capture_output=True, text=True)
    assert result.returncode == 0, result.stderr


@pytest.mark.skipif(RERUN is None, reason="rerun-sdk's CLI is not installed beside python")
@pytest.mark.filterwarnings("ignore:RRD file has no footer")  # rerun --save stopped by Ctrl-C
def test_the_live_viewer_gets_what_the_file_holds(run, chunks):
    """One stream logs the episode to the file's sink and the viewer's: what ``rerun --save``
    kept of the live stream has the file's entities, rows and static parts."""
    _, _, _, live = run
    _, rows, static, timelines = chunks
    _, live_rows, live_static, live_timelines = _chunks(live)
    assert live_rows == rows and live_static == static and live_timelines == timelines
