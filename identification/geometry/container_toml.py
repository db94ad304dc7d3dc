"""Reading and checking a container TOML file (format in DESIGN.md "Files"; examples in assets/containers).

Every field is checked here, and bad input raises one :class:`InputError` sentence naming the field and
its value. The result is the keyword set of a :class:`~.container.Container` in the container frame.
"""

from __future__ import annotations

import hashlib
import math
import tomllib
from pathlib import Path
from typing import Any

from sloshtray.defaults import MAX_LENGTH
from sloshtray.errors import InputError
from sloshtray.identification.geometry.profile import Profile
from sloshtray.identification.geometry.surface_cut import (
    clip_below,
    cut_surface,
    cut_tolerance,
    oriented_outwards,
    rim_level,
    volume_and_moment_below,
)
from sloshtray.identification.geometry.surface_mesh import SurfaceMesh, read_triangles
from sloshtray.identification.model_schema import DENSITY_LIMIT, GRAVITY_LIMIT, GRAVITY_MIN
from sloshtray.identification.pendulum_model import DEFAULT_DENSITY, DEFAULT_GRAVITY

MAX_PROFILE_POINTS = 1000
"""Points of an axisymmetric profile: a wall is a few dozen; 1e5 makes gmsh crawl."""
COMMON_FIELDS = ("name", "kind", "density", "g", "mesh_size", "fill_height", "fill_volume")
KIND_FIELDS = {
    "axisymmetric": ("profile", "smooth"),
    "box": ("size", "height"),
    "mesh": ("mesh",),
}


def container_fields(path: Path) -> dict[str, Any]:
    """Container keyword arguments (all but ``source``) from the TOML file at ``path``."""
    raw = path.read_bytes()
    try:
        data = tomllib.loads(raw.decode("utf-8"))
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as exc:
        raise InputError(f"container file {str(path)!r} is not valid TOML ({exc})") from None
    for key in ("name", "kind"):
        if key not in data:
            raise InputError(f"container file {str(path)!r} misses the field {key!r}")
    name, kind = data["name"], data["kind"]
    if not isinstance(name, str) or not name:
        raise InputError(f"name must be a non-empty string, not {name!r}")
    if kind not in KIND_FIELDS:
        raise InputError(f"kind {kind!r} is unknown; use one of {', '.join(KIND_FIELDS)}")
    allowed = COMMON_FIELDS + KIND_FIELDS[kind]
    for key in data:
        if key not in allowed:
            raise InputError(
                f"field {key!r} is unknown for the kind {kind!r}; its fields are {', '.join(allowed)}"
            )
    fields: dict[str, Any] = {
        "name": name,
        "kind": kind,
        "density": _positive(data, "density", "kg/m³", DEFAULT_DENSITY, DENSITY_LIMIT),
        "g": _positive(
            data, "g", "m/s²", DEFAULT_GRAVITY, GRAVITY_LIMIT, GRAVITY_MIN
        ),  # 1e308 hung
        "mesh_size": _positive(data, "mesh_size", "m", None, MAX_LENGTH),
    }
    digest = hashlib.sha256(raw)
    if kind == "axisymmetric":
        fields.update(_axisymmetric(data))
    elif kind == "box":
        fields.update(_box(data))
    else:
        fields.update(_mesh(data, path.parent, digest))
    fields["content_hash"] = digest.hexdigest()
    return fields


def _axisymmetric(data: dict[str, Any]) -> dict[str, Any]:
    if "profile" not in data:
        raise InputError("an axisymmetric container needs the field 'profile' = [[r, z], ...]")
    smooth = data.get("smooth", False)
    if not isinstance(smooth, bool):
        raise InputError(f"smooth must be true or false, not {smooth!r}")
    if isinstance(data["profile"], list) and len(data["profile"]) > MAX_PROFILE_POINTS:
        raise InputError(
            f"the profile has {len(data['profile'])} points; at most {MAX_PROFILE_POINTS} are "
            "allowed (each becomes a wall segment of the mesh)"
        )
    profile = Profile.from_points(data["profile"], smooth)
    depth = profile.depth

    def volume(height: float) -> float:
        return profile.cut(height).volume_and_moment()[0] if height > 0 else 0.0

    height = _fill_height(data, depth, volume)
    return {"fill_height": height, "profile": profile.shifted(-profile.bottom[1] - height)}


def _box(data: dict[str, Any]) -> dict[str, Any]:
    size = data.get("size")
    if (
        not isinstance(size, list)
        or len(size) != 2
        or not all(_is_number(v) and v > 0 and math.isfinite(v) for v in size)
    ):
        raise InputError(f"size must be two positive lengths [lx, ly] in m, not {size!r}")
    lx, ly = float(size[0]), float(size[1])
    wall = _positive(data, "height", "m", None)
    height = _fill_height(data, wall if wall is not None else math.inf, lambda h: lx * ly * h)
    return {"fill_height": height, "box_size": (lx, ly), "box_height": wall}


def _mesh(data: dict[str, Any], folder: Path, digest: Any) -> dict[str, Any]:
    ref = data.get("mesh")
    if not isinstance(ref, str) or not ref:
        raise InputError(f"mesh must be the path of a surface file, not {ref!r}")
    mesh_path = Path(ref) if Path(ref).is_absolute() else folder / ref
    if mesh_path.is_dir():
        raise InputError(f"mesh file {ref!r} is a folder, not a surface file")
    if not mesh_path.is_file():
        raise InputError(f"mesh file {ref!r} does not exist (looked for {str(mesh_path)!r})")
    digest.update(mesh_path.read_bytes())
    points, triangles = read_triangles(mesh_path)
    if "fill_height" in data or "fill_volume" in data:
        # the container's inside, cut at the fill level
        bottom = float(points[:, 2].min())
        triangles = oriented_outwards(points, triangles, ref)

        def volume(height: float) -> float:
            if height <= 0:
                return 0.0
            level = bottom + height
            clipped = clip_below(points, triangles, level, cut_tolerance(points))
            return volume_and_moment_below(*clipped, level)[0]

        height = _fill_height(data, rim_level(points, triangles) - bottom, volume)
        points, triangles = cut_surface(points, triangles, bottom + height, ref)
    surface = SurfaceMesh.from_arrays(points, triangles, ref)
    height = surface.top - float(surface.points[:, 2].min())
    return {"fill_height": height, "surface": surface.shifted(-surface.top)}


def _fill_height(data: dict[str, Any], rim: float, volume: Any) -> float:
    """The liquid depth from ``fill_height`` or ``fill_volume`` (solved for), checked against the rim."""
    has_height, has_volume = "fill_height" in data, "fill_volume" in data
    if has_height == has_volume:
        raise InputError("give exactly one of fill_height (m) and fill_volume (m³)")
    if has_height:
        value = data["fill_height"]
        if not _is_number(value) or not math.isfinite(value) or value <= 0:
            raise InputError(f"fill_height must be a positive depth in m, not {value!r}")
        if value > rim:
            raise InputError(f"fill_height = {value:g} m lies above the rim ({rim:g} m)")
        return float(value)
    from scipy.optimize import brentq  # slow to import: only a container filled by volume

    value = data["fill_volume"]
    if not _is_number(value) or not math.isfinite(value) or value <= 0:
        raise InputError(f"fill_volume must be a positive volume in m³, not {value!r}")
    if math.isinf(rim):
        return float(brentq(lambda h: volume(h) - value, 0.0, 2 * value / volume(1.0) + 1.0))
    full = volume(rim)
    if value > full:
        raise InputError(
            f"fill_volume = {value:g} m³ is larger than the container ({full:g} m³ up to the rim)"
        )
    return float(brentq(lambda h: volume(h) - value, 0.0, rim, xtol=1e-15, rtol=1e-15))


def _positive(
    data: dict[str, Any],
    key: str,
    unit: str,
    default: float | None,
    limit: float = math.inf,
    low: float = 0.0,
) -> float | None:
    """``data[key]`` (or ``default``) if a number > 0, at least ``low`` and at most ``limit``."""
    if key not in data:
        return default
    value = data[key]
    if not _is_number(value) or not math.isfinite(value) or value <= 0:
        raise InputError(f"{key} must be a positive number in {unit}, not {value!r}")
    if not low <= value <= limit:  # the model JSON's own bounds
        raise InputError(f"{key} must lie within {low:g}..{limit:g} {unit}, not {value!r}")
    return float(value)


def _is_number(value: Any) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool)
