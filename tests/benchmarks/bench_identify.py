"""Benchmark: ``identify martini`` end to end (FE + fit + identifiability), cold and cached.

Run: ``python tests/benchmarks/bench_identify.py``. Cold runs use a fresh, empty cache directory;
"in process" times exclude the Python imports, "command" times are the whole ``sloshtray identify``
process. Goal (issue 3): under 5 s cold with the axisymmetric model.

``--3d [SIZE ...]`` instead identifies the reference cylinder with the 3-D model (default: the
default mesh and 2 mm), each case in a fresh process, on the route the solver takes and, with
``--dense``, also on the dense condensation (the route of every size before issue 15's sparse
identify); it prints CPU and wall time, the measured peak memory above the process's start
(ru_maxrss after the imports) and the memory estimate that refuses sizes (``memory_estimate``).
"""

from __future__ import annotations

import argparse
import os
import resource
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


def _command(cache: Path, *arguments: str) -> tuple[float, float]:
    """Wall time and CPU time (user + system) of one ``sloshtray`` process [s]."""
    sloshtray = Path(sys.executable).with_name("sloshtray")
    env = {**os.environ, "SLOSHTRAY_CACHE_DIR": str(cache)}
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    subprocess.run([str(sloshtray), *arguments], env=env, check=True, capture_output=True)
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return wall, (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def cpu_seconds() -> float:
    """User + system CPU time of this process [s]."""
    usage = resource.getrusage(resource.RUSAGE_SELF)
    return usage.ru_utime + usage.ru_stime


def identify_3d(size: float | None, dense: bool, queue) -> None:
    """Identify the reference cylinder in 3-D at ``size`` (None: default mesh); put the figures."""
    from sloshtray.identification.fe import model as fe_model
    from sloshtray.identification.fe import surface_route
    from sloshtray.identification.fe.memory_estimate import fe_memory
    from sloshtray.identification.fit.identify import identify
    from sloshtray.identification.geometry.container import load_container
    from sloshtray.identification.geometry.mesh_size import default_mesh_size
    from sloshtray.sizes import memory_limit

    container = load_container("cylinder")
    size = size or default_mesh_size(container, "volume")
    elements, estimate = fe_memory(container, "3d", size)
    if dense:  # every surface condensed densely, as identify did before the sparse route
        surface_route.DENSE_SURFACE_LIMIT = float("inf")
        elements, estimate = fe_memory(container, "3d", size)
    built = []
    build = fe_model.build_fe_model
    fe_model.build_fe_model = lambda *a, **k: built.append(build(*a, **k)) or built[-1]
    baseline = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1e3
    start, cpu_start = time.perf_counter(), cpu_seconds()
    with memory_limit(1e12):
        result = identify(container, fe_model="3d", mesh_size=size, use_cache=False)
    seconds, cpu = time.perf_counter() - start, cpu_seconds() - cpu_start
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1e3 - baseline
    fe = built[0]
    route = "dense" if "condensation" in fe.__dict__ else "sparse"
    modes = fe.modal_basis(0).eigenvalues.size - 1
    queue.put(
        (
            size,
            f"{route} {modes}",
            fe.n_dofs,
            fe.surface_dofs.size,
            fe.discretisation.basis.mesh.nelements,
            elements,
            seconds,
            cpu,
            peak,
            estimate,
            result.model.lengths[2],
        )
    )


def main_3d(sizes: list[float | None], dense: bool) -> None:
    # imported here, not at the top: it imports the FE stack, which main times
    from bench_fe_3d import fresh_process

    print(
        f"{'mesh':>8s} {'route, modes':>12s} {'DOFs':>6s} {'surface':>7s} {'elements':>17s} {'time':>7s}"
        f" {'CPU':>7s} {'peak':>8s} {'estimate':>8s} {'est/peak':>8s}  l_3 [mm]"
    )
    for size in sizes:
        for forced in (False, True) if dense else (False,):
            figures = fresh_process(identify_3d, size, forced)
            if figures is None:
                print(f"{size} failed (see the error above)", flush=True)
                continue
            h, route, dofs, surface, elements, guess, seconds, cpu, peak, estimate, l3 = figures
            print(
                f"{h * 1e3:6.2f}mm {route:>12s} {dofs:6d} {surface:7d} {elements:7d} (~{guess:7.0f})"
                f" {seconds:6.1f}s {cpu:6.1f}s {peak / 1e6:6.0f}MB {estimate / 1e6:6.0f}MB"
                f" {estimate / peak:8.2f}  {l3 * 1e3:.6f}",
                flush=True,
            )
    print(f"load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--3d", dest="sizes", nargs="*", type=float, help="3-D cylinder sizes [m]")
    parser.add_argument("--dense", action="store_true", help="also on the dense condensation")
    args = parser.parse_args()
    if args.sizes is not None:
        main_3d(args.sizes or [None, 0.002], args.dense)
        return
    with tempfile.TemporaryDirectory() as tmp:
        os.environ["SLOSHTRAY_CACHE_DIR"] = tmp
        start = time.perf_counter()
        from sloshtray.identification.fit.identifiability import analyse_identifiability
        from sloshtray.identification.fit.identify import identify
        from sloshtray.identification.fit.pendulum_fit import fit_pendulum_model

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
        help_only = _command(Path(tmp), "--help")
        command_cold = _command(Path(tmp), "identify", "martini")
        command_cached = _command(Path(tmp), "identify", "martini")
    print(f"identify martini, axisymmetric FE ({dofs} DOFs), 3 pendulums")
    print(f"  imports                          {imports:7.3f} s")
    print(f"  first call, cold cache            {first:7.3f} s")
    print(f"  cold, in process (best of 3)      {cold:7.3f} s")
    print(
        f"  cached, in process (best of 3)    {cached:7.3f} s   cold/cached {cold / cached:6.1f}x"
    )
    print(f"    of which SLSQP fit alone        {fit:7.3f} s")
    print(f"    of which identifiability SVD    {svd:7.3f} s")
    print("  whole command (wall / CPU; the CPU figure is what a busy machine does not inflate)")
    print(f"    sloshtray --help (imports only) {help_only[0]:7.3f} s / {help_only[1]:.3f} s")
    print(
        f"    identify martini, cold cache    {command_cold[0]:7.3f} s / {command_cold[1]:.3f} s"
        "   (goal < 5 s)"
    )
    print(
        f"    identify martini, cached        {command_cached[0]:7.3f} s / {command_cached[1]:.3f} s"
    )
    print(f"  load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores")


if __name__ == "__main__":
    main()
