"""``episode``'s live-viewer options (--connect [URL], --serve, --spawn): declared by hand, so the
parser stays light; they exclude each other, go with --rrd, and a bad URL or one where no viewer
listens is one sentence and exit 2 before any work. (No display here: the streaming itself is
checked in test_sim_recording.py against a gRPC server the test hosts.)"""

from __future__ import annotations

import socket

import pytest

from sloshtray.sim.cli import build_parser, main
from sloshtray.sim.recording.live import DEFAULT_URL, LiveViewer, live_from_arguments


def _parsed(*words: str):
    return build_parser("episode").parse_args(["episode", "martini", *words])


def test_the_options_parse_with_and_without_rrd():
    assert live_from_arguments(_parsed("--rrd", "e.rrd")) is None
    assert live_from_arguments(_parsed("--serve", "--rrd", "e.rrd")) == LiveViewer("serve")
    assert live_from_arguments(_parsed("--spawn")) == LiveViewer("spawn")
    assert _parsed("--connect").connect == DEFAULT_URL
    with socket.socket() as listening:  # a --connect URL is checked for a listener
        listening.bind(("127.0.0.1", 0))
        listening.listen()
        url = f"rerun+http://127.0.0.1:{listening.getsockname()[1]}/proxy"
        assert live_from_arguments(_parsed("--connect", url, "--rrd", "e.rrd")) == LiveViewer(
            "connect", url
        )


@pytest.mark.parametrize(
    ("words", "message"),
    [
        (["--serve", "--spawn"], "argument --spawn: not allowed with argument --serve"),
        (["--connect", "--serve"], "argument --serve: not allowed with argument --connect"),
        (["--connect", "http://127.0.0.1:9876"], "is not a rerun gRPC URL"),
        (["--connect", "rerun+http://127.0.0.1:9/proxy"], "no rerun viewer answers there"),
    ],
)
def test_bad_combinations_and_urls_are_one_sentence_and_exit_2(words, message, tmp_path, capsys):
    rrd = tmp_path / "e.rrd"
    try:
        status = main(["episode", "martini", *words, "--rrd", str(rrd)])
    except SystemExit as exit_info:  # argparse's refusals
        status = exit_info.code
    err = capsys.readouterr().err.strip()
    assert status == 2 and message in err and len(err.splitlines()) == 1
    assert not rrd.exists()
