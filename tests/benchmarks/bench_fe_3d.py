"""Benchmark of the 3-D FE model's accuracy and cost: cylinders against Bessel, the Martini glass
against its axisymmetric model, per mesh; the earlier uniform default mesh for the ratio.

Run: python tests/benchmarks/bench_fe_3d.py [--fine] [--only MESH ...]   (not collected by pytest)

Each case runs in a fresh process (its peak memory is its own): mesh, assembly and the lowest modes
(``model_modes``: the dense condensation or, on large free surfaces, sparse shift-invert Lanczos).
Errors are those of the first three sway/pitch-excitable frequencies. ``--fine`` adds 2 mm meshes.
"""

from __future__ import annotations

import argparse
import multiprocessing
import resource
import tempfile
import time
from pathlib import Path
from queue import Empty

import numpy as np

from sloshtray.identification import analytic
from sloshtray.identification.fe.model import FEModel, build_fe_model
from sloshtray.identification.fe.sloshing_modes import model_modes
from sloshtray.identification.fe.volume import VolumeDiscretisation
from sloshtray.identification.geometry.container import Container, load_container
from sloshtray.identification.geometry.mesh_size import characteristic_length
from sloshtray.identification.geometry.meshing import volume_mesh
from sloshtray.sizes import memory_limit

CYLINDERS = [(0.040, 0.050), (0.025, 0.040), (0.050, 0.150)]  # (R, h) [m]
EARLIER_FRACTION = 0.073  # the earlier default: uniform, 0.073 x the characteristic length
FINE_MEMORY_LIMIT = 8e9  # [bytes]


def cylinder(directory: Path, radius: float, depth: float) -> Container:
    """A flat-bottomed cylinder of radius R filled to h (30 mm of wall above the liquid)."""
    path = directory / f"cylinder-{radius * 1e3:g}-{depth * 1e3:g}.toml"
    path.write_text(
        f'name = "R{radius * 1e3:g} h{depth * 1e3:g}"\nkind = "axisymmetric"\n'
        f"profile = [[0.0, 0.0], [{radius}, 0.0], [{radius}, {depth + 0.03}]]\n"
        f"fill_height = {depth}\n"
    )
    return load_container(path)


def excited_frequencies(fe: FEModel, count: int = 3) -> np.ndarray:
    """ω [rad/s] of the ``count`` lowest excitable modes."""
    return np.array([m.omega for m in model_modes(fe, 40) if m.excitable][:count])


def cpu_seconds() -> float:
    """User + system CPU time of this process [s] (on a loaded machine, what its wall time would be
    on an idle one, for single-threaded work)."""
    usage = resource.getrusage(resource.RUSAGE_SELF)
    return usage.ru_utime + usage.ru_stime


def run_case(container: Container, mesh: str, reference: np.ndarray, queue) -> None:
    """Mesh, assemble and solve one case; put (errors, seconds, CPU seconds, peak MB, DOFs, surface
    DOFs)."""
    start, cpu_start = time.perf_counter(), cpu_seconds()
    # the mesher's memory estimate counts the dense surface map, which the sparse route of large
    # surfaces never forms: allow the fine meshes past the default 4 GB (the peak is measured)
    with memory_limit(FINE_MEMORY_LIMIT):
        fe = _build(container, mesh)
    errors = excited_frequencies(fe) / reference - 1
    seconds, cpu = time.perf_counter() - start, cpu_seconds() - cpu_start
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1e3
    queue.put((errors, seconds, cpu, peak, fe.n_dofs, fe.surface_dofs.size))


def _build(container: Container, mesh: str) -> FEModel:
    """The FE model of one case: the earlier uniform default, the default or a size [m]."""
    if mesh == "earlier":
        size = EARLIER_FRACTION * characteristic_length(container)
        tets = volume_mesh(container, size, half=True, grading=0.0)
        return FEModel(VolumeDiscretisation.of_mesh(tets, half=True), kind="3d", half=True)
    return build_fe_model(container, "3d", None if mesh == "default" else float(mesh))


def measure(container: Container, mesh: str, reference: np.ndarray) -> tuple | None:
    """run_case in a fresh process."""
    return fresh_process(run_case, container, mesh, reference)


def fresh_process(target, *args) -> tuple | None:
    """``target(*args, queue)`` in a fresh process (its peak memory its own); None when that process
    ends without a result (an error, which it prints, or a kill), so one failing case does not leave
    the benchmark waiting for ever."""
    context = multiprocessing.get_context("spawn")
    queue = context.Queue()
    process = context.Process(target=target, args=(*args, queue))
    process.start()
    while True:
        try:
            result = queue.get(timeout=1.0)
            break
        except Empty:
            if not process.is_alive():
                result = None
                break
    process.join()
    return result


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--fine", action="store_true", help="also 2 mm meshes (minutes)")
    parser.add_argument("--only", nargs="*", help="these meshes alone (earlier, default or a size)")
    args = parser.parse_args()
    meshes = args.only or ["earlier", "default", *(["0.002"] if args.fine else [])]
    print(
        f"{'case':16s} {'mesh':8s} {'DOFs':>7s} {'surface':>7s} {'errors of f1, f2, f3':>30s}"
        f" {'time':>8s} {'CPU':>8s} {'peak':>8s} {'time ratio':>10s}"
    )
    with tempfile.TemporaryDirectory() as folder:
        cases = [
            (cylinder(Path(folder), r, h), analytic.cylinder_frequencies(r, h, 3))
            for r, h in CYLINDERS
        ]
        martini = load_container("martini")
        axisymmetric = [m.omega for m in model_modes(build_fe_model(martini), 3)]
        cases.append((martini, np.array(axisymmetric)))
        for container, reference in cases:
            earlier_seconds = None
            for mesh in meshes:
                result = measure(container, mesh, reference)
                if result is None:
                    print(
                        f"{container.name:16s} {mesh:8s} failed (see the error above)", flush=True
                    )
                    continue
                errors, seconds, cpu, peak, dofs, surface = result
                earlier_seconds = earlier_seconds or seconds
                text = ", ".join(f"{e:+.1e}" for e in errors)
                print(
                    f"{container.name:16s} {mesh:8s} {dofs:7d} {surface:7d} {text:>30s} "
                    f"{seconds:7.1f}s {cpu:7.1f}s {peak:6.0f}MB {seconds / earlier_seconds:9.2f}x",
                    flush=True,
                )


if __name__ == "__main__":
    main()
