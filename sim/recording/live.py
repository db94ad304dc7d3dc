"""A live rerun viewer for ``episode``: rerun's standard ``--connect``/``--serve``/``--spawn`` options.

rerun's own ``rr.script_add_args`` needs rerun when the parser is built, which would make every
``--help`` import it; these are the same options declared by hand (light), mapped when the recording
is logged to rerun's calls: a ``GrpcSink(url)`` (``--spawn``: after ``rr.spawn``, a viewer process,
``rerun`` on the PATH), set beside the ``--rrd`` file's sink on the one stream that logs the episode,
or ``RecordingStream.serve_relay()`` (a gRPC server this process hosts until Ctrl-C;
``.serve_grpc()`` before rerun 0.47; its stream outlives the file, which is written by its own).
They exclude each other and go with ``--rrd FILE``, which stays the default, headless output.
"""

from __future__ import annotations

import argparse
import socket
import sys
import time
from dataclasses import dataclass
from typing import TYPE_CHECKING
from urllib.parse import urlsplit

from sloshtray.errors import InputError, SloshtrayError

if TYPE_CHECKING:
    import rerun as rr
    import rerun.blueprint as rrb

DEFAULT_URL = "rerun+http://127.0.0.1:9876/proxy"
"""rerun's default gRPC address (a viewer started with ``rerun`` listens there; rerun 0.47 names the
path ``/relay`` and still accepts ``/proxy``, the only name before it)."""
_SCHEMES = ("rerun://", "rerun+http://", "rerun+https://")
_PATHS = ("/proxy", "/relay")
_FLAGS = {
    "--serve": "host the recording on a gRPC server for a viewer to open, until Ctrl-C",
    "--spawn": "start a rerun viewer and stream the recording to it",
}


@dataclass(frozen=True)
class LiveViewer:
    """Where the recording streams live: ``mode`` "connect" (to ``url``), "serve" or "spawn"."""

    mode: str
    url: str | None = None

    @property
    def serves(self) -> bool:
        """--serve: the stream hosts the viewer's server and outlives the episode (until Ctrl-C)."""
        return self.mode == "serve"

    def sink(self) -> rr.GrpcSink:
        """The sink that streams to the viewer (--connect's URL; --spawn starts the viewer first),
        to set beside the file's on one stream (``RecordingStream.set_sinks``)."""
        import rerun as rr

        if self.mode == "spawn":
            rr.spawn(connect=False)
            return rr.GrpcSink()  # the spawned viewer's address, rerun's default
        assert self.mode == "connect", "--serve hosts its own server: start_server"
        return rr.GrpcSink(self.url)

    def start_server(self, rec: rr.RecordingStream, blueprint: rrb.Blueprint) -> None:
        """--serve: host ``rec`` on a gRPC server in this process (before anything is logged)."""
        url = serve(rec, default_blueprint=blueprint)
        print(f"serving the recording at {url} (open it with `rerun {url}`)", file=sys.stderr)

    def flush(self, rec: rr.RecordingStream) -> None:
        """Send everything logged to the viewer; one sentence if it stopped answering."""
        try:
            rec.flush()
        except RuntimeError as exc:
            raise SloshtrayError(f"The live rerun viewer stopped answering ({exc}).") from None


def add_live_arguments(parser: argparse.ArgumentParser) -> None:
    """--connect [URL], --serve, --spawn: one at most."""
    group = parser.add_mutually_exclusive_group()
    url_help = f"stream the recording to a running rerun viewer (default {DEFAULT_URL})"
    group.add_argument("--connect", nargs="?", const=DEFAULT_URL, metavar="URL", help=url_help)
    for flag, help_text in _FLAGS.items():
        group.add_argument(flag, action="store_true", help=help_text)


def live_from_arguments(args: argparse.Namespace) -> LiveViewer | None:
    """The live viewer the options ask for (None: none); refuses a URL rerun cannot connect to."""
    if args.connect is not None:
        _check_reachable(args.connect)
        return LiveViewer("connect", args.connect)
    if args.serve:
        return LiveViewer("serve")
    if args.spawn:
        return LiveViewer("spawn")
    return None


def _check_reachable(url: str) -> None:
    """A rerun gRPC URL with something listening at its address (checked before any work: rerun
    itself finds out only when it flushes, after the episode, 7 s later)."""
    parts = urlsplit(url)
    if not (url.startswith(_SCHEMES) and parts.path in _PATHS and parts.hostname):
        raise InputError(
            f"--connect {url!r} is not a rerun gRPC URL (rerun+http://HOST:PORT/proxy or /relay)."
        )
    port = parts.port or (443 if parts.scheme == "rerun+https" else 9876)
    try:
        socket.create_connection((parts.hostname, port), timeout=2.0).close()
    except OSError:
        raise InputError(
            f"--connect {url!r}: no rerun viewer answers there; start one (`rerun`) or use --spawn."
        ) from None


def serve(rec: rr.RecordingStream, **options: object) -> str:
    """Host ``rec`` on a gRPC server in this process; its URL (``serve_relay``, rerun 0.47's name for
    ``serve_grpc``, where it exists)."""
    return (getattr(rec, "serve_relay", None) or rec.serve_grpc)(**options)


def serve_until_interrupted(live: LiveViewer | None, rec: rr.RecordingStream | None) -> None:
    """With --serve, keep ``rec``'s server up (its viewers read from it) until Ctrl-C."""
    if live is None or not live.serves or rec is None:
        return
    print("the recording is served; Ctrl-C to stop", file=sys.stderr)
    try:
        while True:
            time.sleep(1)
    except KeyboardInterrupt:
        pass
    rec.disconnect()
