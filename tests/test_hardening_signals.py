"""Real signals to a real ``python -m sloshtray`` (issue 16, classes 1 and 10).

Ctrl-C (SIGINT) exits 130 quietly at any time, start-up included; SIGTERM exits 143 and leaves no
temporary file. To catch the command with a temporary file on disk, its --json is a FIFO nobody
reads: opening it blocks after the trajectory CSV has been written to its hidden temporary.
"""

import os
import signal
import subprocess
import sys
import time

from sloshtray.identification.analytic import cylinder_model
from sloshtray.identification.model_json import write_model


def _default_ctrl_c() -> None:
    """In the child before exec: Ctrl-C at its default, as in a terminal. A test run started in the
    background inherits SIGINT ignored, and Python then never installs its handler."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def _start(*words: str) -> subprocess.Popen:
    return subprocess.Popen(
        [sys.executable, "-m", "sloshtray", *words],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        preexec_fn=_default_ctrl_c,
    )


def _wait_for(condition, timeout: float = 60.0) -> None:
    deadline = time.monotonic() + timeout
    while not condition():
        assert time.monotonic() < deadline, "the command never reached the awaited state"
        time.sleep(0.02)


def test_ctrl_c_during_start_up_is_quiet_and_exits_130():
    process = _start("episode", "martini", "--duration", "1.6")
    maps = f"/proc/{process.pid}/maps"
    _wait_for(lambda: "numpy" in open(maps).read())  # inside the imports, which take seconds
    process.send_signal(signal.SIGINT)
    _, err = process.communicate(timeout=60)
    assert process.returncode == 130
    assert "Traceback" not in err and err.strip() == "sloshtray episode: interrupted"


def test_ctrl_c_before_main_is_quiet_and_exits_130():
    # The console script imports sloshtray.sim.cli.console first; a SIGINT between that import and
    # main() (or after it) used to print a KeyboardInterrupt traceback.
    code = (
        "import os, signal, time\n"
        "from sloshtray.sim.cli.console import main\n"
        "os.kill(os.getpid(), signal.SIGINT)\n"
        "time.sleep(30)\n"
    )
    process = subprocess.run(
        [sys.executable, "-c", code],
        capture_output=True,
        text=True,
        timeout=60,
        preexec_fn=_default_ctrl_c,
    )
    assert process.returncode == 130
    assert process.stderr == "sloshtray: interrupted\n"


def test_sigterm_while_writing_leaves_no_temporary_file(tmp_path):
    model = tmp_path / "model.json"
    write_model(cylinder_model(0.04, 0.05, 3), model)
    out = tmp_path / "out"
    out.mkdir()
    fifo = tmp_path / "pipe"
    os.mkfifo(fifo)
    process = _start("plan", str(model), "--out", str(out / "a.csv"), "--json", str(fifo))
    _wait_for(lambda: any(name.startswith(".a.") for name in os.listdir(out)))
    time.sleep(0.2)  # blocked opening the FIFO
    process.send_signal(signal.SIGTERM)
    _, err = process.communicate(timeout=60)
    assert process.returncode == 143
    assert "Traceback" not in err and err.strip().endswith("terminated")
    assert os.listdir(out) == []
