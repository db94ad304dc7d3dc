"""Element sizes of the liquid meshes: the defaults, the grading with depth, the checked size.

``default_mesh_size`` gives the size a container is meshed at unless told; ``checked_mesh_size``
refuses a size that is not a positive length or above twice the container's size, and warns about a
coarse one (its expected error); the 3-D size grows with depth (``grading_slope``, up to ``largest_growth``). What a size costs in memory
is the FE's estimate (``identification.fe.memory_estimate``).
"""

from __future__ import annotations

import math
import warnings

from sloshtray.errors import InputError
from sloshtray.identification.geometry.container import Container

# Default element size, tuned on the FE model: meridian 0.01 of the container's characteristic length
# gives the 30 lowest sloshing frequencies converged to 1e-5 (P2 error ~h⁴); volume 0.03 of the
# free surface's extent (on the surface; GRADING below it) gives the first three excitable frequencies
# of a cylinder of any proportions within 8e-4 of Bessel's and the Martini glass's within 5e-4 of
# its axisymmetric model (tests/benchmarks/bench_fe_3d.py).
MESH_SIZE_FRACTION: dict[str, float] = {"meridian": 0.01, "volume": 0.03}
GRADING = 6.0
"""3-D element size at depth d below the free surface: mesh_size x (1 + GRADING d / D), D the free
surface's extent. The sloshing modes decay with depth (mode n as exp(k_n z)), so the deep liquid needs
far fewer elements; the size scales as a whole with mesh_size (a self-similar refinement)."""
MAX_GROWTH = 4.0
"""Largest element size of a graded mesh, in surface element sizes."""

COARSE_FRACTION = 0.5
"""A mesh size above this fraction of the container's size is warned about as inaccurate."""
MAX_COARSE_FRACTION = 2.0
"""A mesh size above this multiple of the container's size is refused (expected error 2.4 %)."""
COARSE_ERROR = 0.6
"""[%] error of the first frequency with mesh_size = the size (cylinder R 40 mm, h 50 mm, whose
size is 80 mm: 3.368 Hz against 3.3483 Hz analytic; 0.15 % at half that size, so ~ mesh_size²)."""


def characteristic_length(container: Container) -> float:
    """The largest of the free-surface extents and the depth [m]."""
    return max(*container.free_surface_size, container.fill_height)


def default_mesh_size(container: Container, model: str = "volume") -> float:
    """Element size [m] for ``model`` ('meridian' or 'volume'): the TOML's mesh_size, else a fraction
    of the characteristic length (meridian) or of the free surface's extent (volume, on the surface)."""
    if container.mesh_size is not None:
        return container.mesh_size
    if model == "volume":
        return MESH_SIZE_FRACTION[model] * max(container.free_surface_size)
    return MESH_SIZE_FRACTION[model] * characteristic_length(container)


def checked_mesh_size(
    mesh_size: float | None,
    container: Container,
    model: str,
) -> float:
    """``mesh_size`` (default: ``default_mesh_size``) if it is a positive length, else InputError; a
    size above COARSE_FRACTION of the container is warned about with its expected error."""
    size = default_mesh_size(container, model) if mesh_size is None else mesh_size
    if not (isinstance(size, int | float) and math.isfinite(size) and size > 0):
        raise InputError(f"mesh_size must be a positive length in m, not {mesh_size!r}")
    length = characteristic_length(container)
    if size > MAX_COARSE_FRACTION * length:  # a mesh of a few elements models nothing
        raise InputError(
            f"mesh_size {size:g} m is more than {MAX_COARSE_FRACTION:g} times the size of the "
            f"container {container.name!r} ({length:g} m); give a smaller one."
        )
    if size > COARSE_FRACTION * length:
        expected = COARSE_ERROR * (size / length) ** 2
        warnings.warn(
            f"mesh_size {size:g} m is coarse for a container of size {length:g} m: expect the first "
            f"frequency off by about {expected:.2g} % ({COARSE_ERROR:g} % x (mesh_size / size)², "
            "as measured on the reference cylinder) and higher modes by more.",
            UserWarning,
            stacklevel=3,
        )
    return float(size)


def grading_slope(container: Container, size: float, grading: float) -> float:
    """Growth of the element size per unit depth: grading x size / D."""
    return grading * size / max(container.free_surface_size)


def largest_growth(container: Container, size: float, slope: float) -> float:
    """Largest element size over surface size: 1 + slope x depth / size, at most MAX_GROWTH."""
    return min(MAX_GROWTH, 1.0 + slope * container.fill_height / size)
