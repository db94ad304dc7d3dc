"""A filled container: the liquid body that the FE model meshes, with its volume, mass and centre of mass.

Three kinds (DESIGN.md "Files"): ``axisymmetric`` (a wall profile r(z) revolved about the axis), ``box``
(a rectangular tank) and ``mesh`` (a closed surface of the liquid body, or a container's inner surface
cut at a fill level). Everything here is in the
container frame: z up along the axis, z = 0 at the undisturbed free surface, z = −h at the lowest point.
Volume and centre of mass come from exactly the geometry that ``meshing`` hands to gmsh.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from pathlib import Path
from typing import Any

import numpy as np

from sloshtray.errors import InputError
from sloshtray.identification.geometry.container_toml import container_fields
from sloshtray.identification.geometry.profile import Profile
from sloshtray.identification.geometry.surface_mesh import SurfaceMesh
from sloshtray.identification.model_schema import LENGTH_LIMIT
from sloshtray.resources import asset_path

MIN_EXTENT = 1e-4
"""[m] The smallest extent of a liquid (0.1 mm; gmsh fails on geometry far below its tolerance)."""


@dataclass(frozen=True, eq=False)
class Container:
    """A container filled to depth ``fill_height`` [m]; geometry in the container frame.

    Kind-specific geometry: ``profile`` (axisymmetric: the whole inner wall up to the rim),
    ``box_size`` (box: lengths along x and y [m]) and ``box_height`` (its wall height, or None),
    ``surface`` (mesh: the liquid body's closed surface).
    """

    name: str
    kind: str
    source: str
    content_hash: str
    density: float
    g: float
    fill_height: float
    mesh_size: float | None = None
    profile: Profile | None = None
    box_size: tuple[float, float] | None = None
    box_height: float | None = None
    surface: SurfaceMesh | None = None

    @cached_property
    def wetted_profile(self) -> Profile:
        """The wetted wall (axisymmetric): from the bottom point (0, −h) to the free surface (R, 0)."""
        return self._profile.cut(self.fill_height)

    @cached_property
    def _volume_and_depth(self) -> tuple[float, float]:
        h = self.fill_height
        if self.kind == "axisymmetric":
            volume, moment = self.wetted_profile.volume_and_moment()
            return volume, h - moment / volume
        if self.kind == "box":
            lx, ly = self.free_surface_size
            return lx * ly * h, h / 2
        volume, centroid = self._surface.volume_and_centroid()
        return volume, -float(centroid[2])

    @property
    def volume(self) -> float:
        """Liquid volume [m³]."""
        return self._volume_and_depth[0]

    @property
    def liquid_mass(self) -> float:
        """Liquid mass ρV [kg]."""
        return self.density * self.volume

    @property
    def centre_of_mass_depth(self) -> float:
        """Depth of the liquid's centre of mass below the free surface [m] (positive)."""
        return self._volume_and_depth[1]

    @property
    def free_surface_radius(self) -> float:
        """Radius of the undisturbed free surface [m] (axisymmetric kind)."""
        return float(self.wetted_profile.rim[0])

    @property
    def free_surface_size(self) -> tuple[float, float]:
        """Extents (lx, ly) of the free surface along x and y [m]."""
        if self.kind == "axisymmetric":
            return (2 * self.free_surface_radius,) * 2
        if self.kind == "box":
            assert self.box_size is not None
            return self.box_size
        surface = self._surface
        top = surface.points[np.unique(surface.triangles[surface.top_triangles()])]
        lx, ly = np.ptp(top[:, :2], axis=0)
        return float(lx), float(ly)

    def wall_profile(self, per_piece: int = 24) -> np.ndarray:
        """(n, 2) array of (r, z) [m] along the wetted wall, bottom point first (axisymmetric)."""
        return self.wetted_profile.sample(per_piece)

    def rim_profile(self, per_piece: int = 24) -> np.ndarray:
        """(n, 2) array of (r, z) [m] along the whole inner wall up to the rim (axisymmetric)."""
        return self._profile.sample(per_piece)

    def summary(self) -> dict[str, Any]:
        """The record of this container in model JSON files (SI units)."""
        record: dict[str, Any] = {
            "name": self.name,
            "kind": self.kind,
            "source": self.source,
            "content_hash": self.content_hash,
            "volume": self.volume,
            "liquid_mass": self.liquid_mass,
            "fill_height": self.fill_height,
        }
        if self.kind == "axisymmetric":
            record["free_surface_radius"] = self.free_surface_radius
        else:
            record["free_surface_size"] = list(self.free_surface_size)
        record["centre_of_mass_depth"] = self.centre_of_mass_depth
        record["density"] = self.density
        record["g"] = self.g
        return record

    def describe(self) -> str:
        """One line for people: volume, mass, fill, free-surface size and centre of mass, in mm and mL."""
        if self.kind == "axisymmetric":
            surface = f"free-surface radius {1e3 * self.free_surface_radius:.2f} mm"
        else:
            lx, ly = self.free_surface_size
            surface = f"free surface {1e3 * lx:.2f} x {1e3 * ly:.2f} mm"
        return (
            f"{self.name}: {1e6 * self.volume:.2f} mL, {self.liquid_mass:.4f} kg of liquid, "
            f"fill {1e3 * self.fill_height:.2f} mm, {surface}, "
            f"centre of mass {1e3 * self.centre_of_mass_depth:.3f} mm below the surface"
        )

    @property
    def _profile(self) -> Profile:
        if self.profile is None:
            raise TypeError(f"a {self.kind} container has no wall profile")
        return self.profile

    @property
    def _surface(self) -> SurfaceMesh:
        if self.surface is None:
            raise TypeError(f"a {self.kind} container has no surface mesh")
        return self.surface


def preset_names() -> list[str]:
    """Names of the shipped container presets (the TOML files in ``assets/containers``)."""
    return sorted(p.stem for p in asset_path("containers").glob("*.toml"))


def _sized(container: Container) -> Container:
    """The container, if its liquid's extents (free surface, depth) lie within MIN_EXTENT and the
    model JSON's LENGTH_LIMIT: 1e308 overflowed the mesh estimate, 1e-300 failed in gmsh."""
    extents = (*container.free_surface_size, container.fill_height)
    if not all(MIN_EXTENT <= e <= LENGTH_LIMIT for e in extents):
        raise InputError(
            f"container {container.name!r} holds liquid {' x '.join(f'{e:g}' for e in extents)} m "
            f"(free surface x depth); each must lie within {MIN_EXTENT:g}..{LENGTH_LIMIT:g} m"
        )
    return container


def load_container(spec: str | Path) -> Container:
    """The container of a preset name (``martini``, ``cylinder``, ...) or of a TOML file path."""
    path = Path(spec)
    looks_like_path = isinstance(spec, Path) or path.suffix != "" or len(path.parts) > 1
    if not looks_like_path and str(spec) in preset_names():
        return _sized(
            Container(
                **container_fields(asset_path("containers", f"{spec}.toml")), source=str(spec)
            )
        )
    if path.is_dir():
        raise InputError(f"container {str(spec)!r} is a folder, not a container TOML file")
    if path.is_file():
        return _sized(Container(**container_fields(path), source=str(spec)))
    if looks_like_path:
        raise InputError(f"container file {str(spec)!r} does not exist")
    raise InputError(
        f"container {str(spec)!r} is neither a preset ({', '.join(preset_names())}) nor a TOML file"
    )
