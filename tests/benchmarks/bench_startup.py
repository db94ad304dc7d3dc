"""Benchmark of start-up: whole processes, as a user waits for them, against an older commit.

Run: python tests/benchmarks/bench_startup.py [--old REF] [--repeats N]   (not collected by pytest)

Times ``sloshtray --help``, every ``sloshtray COMMAND --help`` and ``sloshtray plan martini`` (a
cached model: the identification cache of SLOSHTRAY_CACHE_DIR is filled first) as fresh
``python -m sloshtray`` processes, for this checkout and for REF (default: the commit before the
start-up work, e9728fc), unpacked into a temporary folder (git archive) put first on PYTHONPATH. The
runs alternate between the two, so a loaded machine slows both alike; each figure is the fastest of
N runs, and the ratio old / new is printed beside it.

Two bytecode settings: as this environment runs Python (PYTHONDONTWRITEBYTECODE=1: every module
compiled from source at each start) and as an installed wheel does (compiled once; here into a
temporary PYTHONPYCACHEPREFIX, warmed by one run).
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
OLD = "e9728fc"  # main just before the start-up work (issue 11/15)
COMMANDS = (
    "modes",
    "identify",
    "plan",
    "evaluate",
    "robustness",
    "episode",
    "export",
    "validate",
    "sweep",
    "replay",
)


def wall_time(words: list[str], env: dict[str, str]) -> float:
    """The wall time [s] of one ``python -m sloshtray WORDS`` (inf when it fails)."""
    start = time.perf_counter()
    done = subprocess.run(
        [sys.executable, "-m", "sloshtray", *words],
        env=env,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        check=False,
    )
    return time.perf_counter() - start if done.returncode == 0 else float("inf")


def old_checkout(ref: str, folder: Path) -> Path:
    """The files of ``ref`` (git archive) importable as ``sloshtray``: the repository root is the
    package, so it is unpacked as ``folder/path/sloshtray``; returns the folder for PYTHONPATH."""
    package = folder / "path" / "sloshtray"
    package.mkdir(parents=True)
    archive = subprocess.run(
        ["git", "-C", str(ROOT), "archive", ref], check=True, capture_output=True
    ).stdout
    subprocess.run(["tar", "-x", "-C", str(package)], input=archive, check=True)
    return folder / "path"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--old", default=OLD, help=f"the commit to compare with ({OLD})")
    parser.add_argument("--repeats", type=int, default=5, help="runs per figure (5)")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        old_path = old_checkout(args.old, folder)
        base = dict(os.environ, PYTHONDONTWRITEBYTECODE="1")
        base.pop("PYTHONPYCACHEPREFIX", None)
        subprocess.run(  # fill the identification cache (both commits share its keys)
            [sys.executable, "-m", "sloshtray", "plan", "martini"],
            env=base,
            stdout=subprocess.DEVNULL,
            check=True,
        )
        cases = [["--help"], *([c, "--help"] for c in COMMANDS), ["plan", "martini"]]
        for label, bytecode in (("compiled at every start", False), ("compiled once", True)):
            envs = {}
            for name, extra in (("old", {"PYTHONPATH": str(old_path)}), ("new", {})):
                env = dict(base, **extra)
                if bytecode:
                    env.pop("PYTHONDONTWRITEBYTECODE")
                    env["PYTHONPYCACHEPREFIX"] = str(folder / f"pycache-{name}")
                    for words in cases:  # write the bytecode
                        wall_time(words, env)
                envs[name] = env
            print(f"\nbytecode {label}; fastest of {args.repeats} [s], old = {args.old}")
            print(f"{'command':<28} {'old':>8} {'new':>8} {'old/new':>8}")
            for words in cases:
                runs = [
                    (wall_time(words, envs["old"]), wall_time(words, envs["new"]))
                    for _ in range(args.repeats)
                ]
                old, new = (min(column) for column in zip(*runs, strict=True))
                print(
                    f"{'sloshtray ' + ' '.join(words):<28} {old:8.3f} {new:8.3f} {old / new:8.1f}"
                )
    print(f"\nload average at the end: {os.getloadavg()[0]:.2f} (2 cores)")


if __name__ == "__main__":
    main()
