"""Benchmark: ``identify martini`` end to end (FE + fit + identifiability), cold and cached.

Run: ``python tests/benchmarks/bench_identify.py``. Cold runs use a fresh, empty cache directory;
"in process" times exclude the Python imports, "command" times are the whole ``sloshtray identify``
process. Goal (issue 3): under 5 s cold with the axisymmetric model.
"""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path


def _timed(function, repeat: int = 3) -> float:
    best = float("inf")
    for _ in range(repeat):
        start = time.perf_counter()
        function()
        best = min(best, time.perf_counter() - start)
    return best


def _command(cache: Path) -> float:
    sloshtray = Path(sys.executable).with_name("sloshtray")
    env = {**os.environ, "SLOSHTRAY_CACHE_DIR": str(cache)}
    start = time.perf_counter()
    subprocess.run(
        [str(sloshtray), "identify", "martini"], env=env, check=True, capture_output=True
    )
    return time.perf_counter() - start


def main() -> None:
    with tempfile.TemporaryDirectory() as tmp:
        os.environ["SLOSHTRAY_CACHE_DIR"] = tmp
        start = time.perf_counter()
        from sloshtray.identification.identifiability import analyse_identifiability
        from sloshtray.identification.identify import identify
        from sloshtray.identification.pendulum_fit import fit_pendulum_model

        imports = time.perf_counter() - start
        first = time.perf_counter()
        result = identify("martini")
        first = time.perf_counter() - first
        cold = _timed(lambda: identify("martini", use_cache=False))
        cached = _timed(lambda: identify("martini"))
        fit = _timed(
            lambda: fit_pendulum_model(
                result.fe.fit, result.model.lengths, result.scales, result.model.density
            )
        )
        svd = _timed(
            lambda: analyse_identifiability(
                result.model, result.grid.omega, result.pivot_height, result.scales
            )
        )
        dofs = result.model.identification["fe"]["dofs"]
    with tempfile.TemporaryDirectory() as tmp:
        command_cold = _command(Path(tmp))
        command_cached = _command(Path(tmp))
    print(f"identify martini, axisymmetric FE ({dofs} DOFs), 3 pendulums")
    print(f"  imports                          {imports:7.3f} s")
    print(f"  first call, cold cache            {first:7.3f} s")
    print(f"  cold, in process (best of 3)      {cold:7.3f} s")
    print(
        f"  cached, in process (best of 3)    {cached:7.3f} s   cold/cached {cold / cached:6.1f}x"
    )
    print(f"    of which SLSQP fit alone        {fit:7.3f} s")
    print(f"    of which identifiability SVD    {svd:7.3f} s")
    print(f"  command, cold cache               {command_cold:7.3f} s   (goal < 5 s)")
    print(f"  command, cached                   {command_cached:7.3f} s")


if __name__ == "__main__":
    main()
