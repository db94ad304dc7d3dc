"""Benchmark of the FE model on the Martini glass: meshing, 30 modes, 150-frequency transfer functions.

Run: python tests/benchmarks/bench_fe.py [--reference]   (not collected by pytest)

Goals (issue 2): the whole axisymmetric analysis at 1e-5 accuracy under 2 s; 3-D at the paper's
resolution (about 2900 P2 nodes, half model) under 20 s. ``--reference`` also measures the accuracy of
the default axisymmetric mesh against a mesh of half its size (slow: tens of seconds).
"""

from __future__ import annotations

import argparse
import time

import numpy as np
from scipy.sparse.linalg import spsolve

from sloshtray.identification.fe.harmonic_response import harmonic_response
from sloshtray.identification.fe.model import build_fe_model
from sloshtray.identification.fe.sloshing_modes import compute_modes
from sloshtray.identification.geometry.container import load_container
from sloshtray.identification.geometry.mesh_size import default_mesh_size
from sloshtray.identification.geometry.meshing import meridian_mesh, volume_mesh

OMEGA = 2 * np.pi * np.linspace(0.0, 7.5, 150)  # Sect. 5.2: 150 points, 0-7.5 Hz


def timed(function, *args, **kwargs):
    """(result, seconds) of one call."""
    start = time.perf_counter()
    result = function(*args, **kwargs)
    return result, time.perf_counter() - start


def bench(model: str) -> np.ndarray:
    """Print the timings of one discretisation; returns the 30 frequencies [Hz]."""
    container = load_container("martini")
    cpu = time.process_time()
    if model == "axisymmetric":
        _, t_mesh = timed(meridian_mesh, container)
    else:
        _, t_mesh = timed(volume_mesh, container, half=True)
    modes, t_modes = timed(compute_modes, container, 30, model=model)
    fe, t_build = timed(build_fe_model, container, model)
    _, t_condense = timed(lambda: fe.condensation)
    response, t_tf = timed(harmonic_response, fe, OMEGA, -container.fill_height)
    A = (fe.K - OMEGA[40] ** 2 / fe.g * fe.M_s).tocsc()
    _, t_solve = timed(spsolve, A, fe.density * OMEGA[40] ** 2 * fe.force_x)
    total = t_modes + t_build + t_condense + t_tf
    cpu = time.process_time() - cpu
    size = default_mesh_size(container, "meridian" if model == "axisymmetric" else "volume")
    print(
        f"\n{model}: {fe.n_dofs} P2 DOFs ({fe.surface_dofs.size} on the free surface), "
        f"mesh size {size * 1e3:.2f} mm"
    )
    print(f"  mesh                        {t_mesh:7.3f} s")
    orders = "" if model == "3d" else f"   orders 0-{max(m.azimuthal_order for m in modes)}"
    print(f"  30 modes (mesh included)    {t_modes:7.3f} s{orders}")
    print(f"  FE model (m = 1 / 3-D)      {t_build:7.3f} s")
    print(f"  condensation                {t_condense:7.3f} s")
    print(
        f"  150 frequencies, sway+pitch {t_tf:7.3f} s   (one direct solve {t_solve:.3f} s: "
        f"{t_tf / t_solve:.1f} solves' worth for 300 responses)"
    )
    print(
        f"  whole analysis              {total:7.3f} s   (process CPU time, meshing twice: {cpu:.3f} s)"
    )
    excited = [f"{m.frequency_hz:.4f}" for m in modes if m.excitable]
    print(
        f"  excited modes [Hz]: {', '.join(excited)};  H_xx/ω² at 0.05 Hz / m_liq = "
        f"{response.H_xx[1] / OMEGA[1] ** 2 / fe.liquid_mass:.6f}"
    )
    return np.array([m.frequency_hz for m in modes])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--reference", action="store_true", help="also check the 1e-5 accuracy")
    args = parser.parse_args()
    axisymmetric = bench("axisymmetric")
    volume = bench("3d")
    print(
        f"\n3-D vs axisymmetric, first 8 frequencies: max relative difference "
        f"{np.abs(volume[:8] / axisymmetric[:8] - 1).max():.2e}"
    )
    if args.reference:
        container = load_container("martini")
        fine = default_mesh_size(container, "meridian") / 2
        reference, seconds = timed(compute_modes, container, 30, mesh_size=fine)
        error = np.abs(axisymmetric / np.array([m.frequency_hz for m in reference]) - 1).max()
        print(
            f"default axisymmetric mesh vs half its size ({seconds:.1f} s): max relative "
            f"difference over 30 modes {error:.2e} (P2: the default's error is ~16/15 of it)"
        )


if __name__ == "__main__":
    main()
