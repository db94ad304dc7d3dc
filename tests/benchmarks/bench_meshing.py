"""Meshing benchmark: time, size and volume error of the P2 meshes of every preset.

Not collected by pytest. Run: python tests/benchmarks/bench_meshing.py
Volume error = mesh volume (∫2πr dA on the meridian, ∫dV in 3-D) against the container's exact volume.
"""

from __future__ import annotations

import time

import numpy as np
from skfem import Basis, ElementTetP2, ElementTriP2, Functional

from sloshtray.identification.geometry.container import load_container, preset_names
from sloshtray.identification.geometry.mesh_size import default_mesh_size
from sloshtray.identification.geometry.meshing import meridian_mesh, volume_mesh


@Functional
def revolved_volume(w):
    return 2 * np.pi * w.x[0]


@Functional
def volume(w):
    return 1.0 + 0.0 * w.x[0]


def timed(function, *args, **kwargs):
    """(result, best wall time [s] of 3 runs)."""
    best = np.inf
    for _ in range(3):
        start = time.perf_counter()
        result = function(*args, **kwargs)
        best = min(best, time.perf_counter() - start)
    return result, best


def report(label: str, mesh, basis, functional, exact: float, seconds: float) -> None:
    inverted = np.any(basis.mapping.detDF(basis.quadrature[0]) <= 0)
    error = functional.assemble(basis) / exact - 1
    print(
        f"{label:34s} {mesh.nelements:7d} el {basis.N:7d} P2 nodes  {seconds * 1e3:8.1f} ms"
        f"  vol err {error:+.2e}{'  INVERTED' if inverted else ''}"
    )


def main() -> None:
    for name in preset_names():
        c = load_container(name)
        if c.kind == "axisymmetric":
            size = default_mesh_size(c, "meridian")
            mesh, seconds = timed(meridian_mesh, c)
            basis = Basis(mesh, ElementTriP2())
            report(
                f"{name} meridian h={size * 1e3:.2f} mm",
                mesh,
                basis,
                revolved_volume,
                c.volume,
                seconds,
            )
        size = default_mesh_size(c, "volume")
        for half in (False, True) if c.kind != "mesh" else (False,):
            mesh, seconds = timed(volume_mesh, c, half=half)
            basis = Basis(mesh, ElementTetP2())
            exact = c.volume / (2 if half else 1)
            label = f"{name} {'half' if half else 'whole'} h={size * 1e3:.2f} mm"
            report(label, mesh, basis, volume, exact, seconds)
    c = load_container("martini")
    print("martini meridian convergence and half model at the paper's resolution (~2900 P2 nodes):")
    for size in (0.004, 0.002, 0.001, 0.0005):
        mesh, seconds = timed(meridian_mesh, c, size)
        report(
            f"  meridian h={size * 1e3:.2f} mm",
            mesh,
            Basis(mesh, ElementTriP2()),
            revolved_volume,
            c.volume,
            seconds,
        )
    for size in (0.008, 0.004, 0.002):
        mesh, seconds = timed(volume_mesh, c, size, half=True)
        report(
            f"  half h={size * 1e3:.2f} mm",
            mesh,
            Basis(mesh, ElementTetP2()),
            volume,
            c.volume / 2,
            seconds,
        )


if __name__ == "__main__":
    main()
