"""The glass with its liquid as a dm_control MJCF part: bracket, glass, frozen mass and hinged pendulums.

The part's root frame is the flange (z along the flange normal); attach it at the robot's
``attachment_site``. Inside it one body is the container, placed at the container frame (z up along
the glass axis, origin at the undisturbed free surface, DESIGN.md) ``flange_offset`` along the flange
normal, turned by R_flange_container = Rx(π) (:mod:`sloshtray.rotations`) so that the glass stands upright under a flange that points down:

- ``glass``: the rigid bracket (box geoms carrying ``bracket_mass``) and the glass (a revolved mesh
  with a wall thickness, plus stem and foot cylinders; mass and inertia from glass density and volume);
  the site ``container_frame`` marks the container origin.
- ``liquid``: welded to the glass; its inertial is the frozen mass m0 at depth L0 with inertia I0
  about the pitch and roll axes (paper Fig. 2; the liquid does not turn with a yaw, so no inertia
  about the axis). Sensors give the centre, momentum and angular momentum of the whole liquid (frozen
  mass and pendulums), from which the liquid's reaction on the container follows (see
  ``episode_metrics.liquid_reaction``), and the pose of ``container_frame``.
- ``pendulum_i``: hinged at depth L_i on the axis by two hinges, about y (the paper's φ_i, same sign
  as eq. (6)) and about x, with a point mass m_i a rod length l_i below the pivot. The rod is massless,
  nothing collides, and each hinge has viscous damping 2 ζ_i m_i l_i² ω_i so that mode i decays with
  damping ratio ζ_i (default 0, the paper's undamped model).

At rest the liquid bodies weigh m0 + Σ m_i and balance about the model's centre of mass, as the
liquid does (constraint (15c) and Sect. 5.3).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt
from dm_control import mjcf

from sloshtray.defaults import WALL_THICKNESS
from sloshtray.errors import InputError
from sloshtray.identification.pendulum_model import PendulumModel
from sloshtray.lengths import check_length
from sloshtray.rotations import QUAT_WXYZ_FLANGE_CONTAINER, R_FLANGE_CONTAINER
from sloshtray.sim.episode.glass_mesh import check_profile, glass_mesh

# Radius of gyration of the "point" masses [m]: MuJoCo needs a positive inertia on moving bodies;
# 1e-5 m adds m·1e-10 kg m² against m l² ≈ m·1e-4 kg m² (a relative 1e-6 on the frequency).
POINT_MASS_GYRATION = 1e-5


@dataclass(frozen=True)
class GlassOptions:
    """Glass, stem, foot and bracket dimensions [m], densities [kg/m³] and mounting."""

    wall_thickness: float = WALL_THICKNESS
    glass_density: float = 2500.0  # soda-lime glass
    stem_length: float = 0.07
    stem_radius: float = 0.004
    foot_radius: float = 0.035
    foot_thickness: float = 0.004
    bracket_mass: float = 0.15  # [kg] aluminium C-bracket from the flange to the stem
    bracket_width: float = 0.02
    flange_offset: float = 0.12  # free surface below the flange, along the flange normal
    segments: int = 48  # facets of the revolved glass mesh

    def validate(self) -> None:
        """InputError naming the first dimension not positive or beyond ±MAX_LENGTH."""
        for name in (
            "wall_thickness",
            "glass_density",
            "stem_radius",
            "foot_radius",
            "foot_thickness",
            "bracket_width",
            "flange_offset",
        ):
            if not getattr(self, name) > 0:
                raise InputError(f"{_label(name)} must be positive, got {getattr(self, name)!r}.")
        for name in ("stem_length", "bracket_mass"):
            if getattr(self, name) < 0:
                raise InputError(f"{_label(name)} must be >= 0, got {getattr(self, name)!r}.")
        for name in (
            "wall_thickness",
            "stem_length",
            "stem_radius",
            "foot_radius",
            "flange_offset",
        ):
            check_length(_label(name), getattr(self, name))  # 1e308 m: non-finite


_OPTIONS = {"wall_thickness": "--wall-thickness"}
"""The fields the command line sets: a refusal names their option too."""


def _label(field: str) -> str:
    option = f" ({_OPTIONS[field]})" if field in _OPTIONS else ""
    return f"The glass option {field}{option}"


def damping_coefficients(model: PendulumModel, damping_ratios: npt.ArrayLike | None) -> np.ndarray:
    """Hinge damping d_i = 2 ζ_i m_i l_i² ω_i [N m s/rad] that gives mode i the damping ratio ζ_i."""
    n = model.n_pendulums
    zeta = np.zeros(n) if damping_ratios is None else np.asarray(damping_ratios, dtype=float)
    if zeta.shape != (n,):
        raise InputError(f"damping_ratios needs {n} values (one per pendulum), got {zeta.tolist()}")
    if not np.all(np.isfinite(zeta)) or np.any(zeta < 0):
        raise InputError(f"damping_ratios must be finite and >= 0, got {zeta.tolist()}")
    return 2 * zeta * model.masses * model.lengths**2 * model.natural_frequencies


def _check_model(model: PendulumModel) -> None:
    if not model.frozen.m > 0:
        raise InputError(
            f"frozen mass m0 must be positive for the MuJoCo part, got {model.frozen.m!r}"
        )
    if model.frozen.I < 0:
        raise InputError(f"frozen inertia I0 must be >= 0, got {model.frozen.I!r}")
    for i, p in enumerate(model.pendulums, start=1):
        if not (p.m > 0 and p.l > 0):
            raise InputError(f"pendulum {i} needs positive m and l, got m={p.m!r}, l={p.l!r}")


@dataclass
class GlassPart:
    """The MJCF part and handles to its elements (bind them on the composed physics)."""

    mjcf_model: mjcf.RootElement
    model: PendulumModel
    options: GlassOptions
    glass: mjcf.Element
    liquid: mjcf.Element
    pendulums: list[mjcf.Element]
    hinges_y: list[mjcf.Element]  # φ_i, about the container's y axis
    hinges_x: list[mjcf.Element]
    container_frame: mjcf.Element
    com_sensor: mjcf.Element  # centre of mass of the liquid, world [m]
    velocity_sensor: mjcf.Element  # velocity of that centre, world [m/s]
    angular_momentum_sensor: mjcf.Element  # about that centre, world [kg m²/s]
    position_sensor: mjcf.Element  # container origin in the world [m]
    orientation_sensor: mjcf.Element  # container frame → world, quaternion (w, x, y, z)

    @property
    def tool_position(self) -> np.ndarray:
        """Container origin in the flange frame [m] (for the IK tool site)."""
        return np.array([0.0, 0.0, self.options.flange_offset])

    @property
    def tool_rotation(self) -> np.ndarray:
        """R_flange_container: the container frame in the flange frame (``rotations``, Rx(π))."""
        return R_FLANGE_CONTAINER.copy()


def _add_bracket(
    glass: mjcf.Element, options: GlassOptions, rim_radius: float, grip_z: float
) -> None:
    """A C-bracket on the container's −y side: flange plate, an upright beside the bowl, a grip arm."""
    w = options.bracket_width
    h = w / 4  # plate thickness
    top, reach = options.flange_offset, rim_radius + 2 * w
    boxes = {
        "bracket_top": ((0.0, -reach / 2, top - h / 2), (w / 2, reach / 2 + w / 2, h / 2)),
        "bracket_side": ((0.0, -reach, (top + grip_z) / 2), (w / 2, h / 2, (top - grip_z) / 2)),
        "bracket_grip": ((0.0, -reach / 2, grip_z), (w / 2, reach / 2, h / 2)),
    }
    volumes = {name: np.prod(size) for name, (_, size) in boxes.items()}
    total = sum(volumes.values())
    for name, (pos, size) in boxes.items():
        glass.add(
            "geom",
            name=name,
            type="box",
            pos=pos,
            size=size,
            mass=options.bracket_mass * volumes[name] / total,
            rgba=(0.6, 0.6, 0.65, 1.0),
            contype=0,
            conaffinity=0,
        )


def build_glass_part(
    model: PendulumModel,
    inner_profile: npt.ArrayLike,
    options: GlassOptions | None = None,
    damping_ratios: npt.ArrayLike | None = None,
) -> GlassPart:
    """The glass-and-liquid MJCF part for a pendulum model and the container's inner wall profile.

    ``inner_profile``: (r, z) [m] of the wetted wall from the bottom point up to the rim, in the
    container frame (z = 0 at the free surface). ``damping_ratios``: ζ_i per pendulum (default 0).
    """
    options = options or GlassOptions()
    options.validate()
    _check_model(model)
    profile = check_profile(inner_profile)
    damping = damping_coefficients(model, damping_ratios)

    root = mjcf.RootElement(model="glass")
    root.compiler.angle = "radian"
    glass = root.worldbody.add(
        "body", name="glass", pos=(0.0, 0.0, options.flange_offset), quat=QUAT_WXYZ_FLANGE_CONTAINER
    )
    wall = glass_mesh(profile, options.wall_thickness, options.segments)
    root.asset.add("mesh", name="bowl", file=mjcf.Asset(wall.to_msh(), ".msh"), inertia="exact")
    glass_style = {"rgba": (0.75, 0.85, 0.95, 0.35), "contype": 0, "conaffinity": 0}
    glass_density = options.glass_density
    glass.add("geom", name="bowl", type="mesh", mesh="bowl", density=glass_density, **glass_style)
    bottom = profile[0, 1] - options.wall_thickness
    foot_top = bottom - options.stem_length
    if options.stem_length > 0:
        glass.add(
            "geom",
            name="stem",
            type="cylinder",
            fromto=(0, 0, bottom, 0, 0, foot_top),
            size=(options.stem_radius,),
            density=glass_density,
            **glass_style,
        )
    glass.add(
        "geom",
        name="foot",
        type="cylinder",
        fromto=(0, 0, foot_top, 0, 0, foot_top - options.foot_thickness),
        size=(options.foot_radius,),
        density=glass_density,
        **glass_style,
    )
    _add_bracket(glass, options, float(profile[:, 0].max()), (bottom + foot_top) / 2)
    container_frame = glass.add("site", name="container_frame", size=(0.004,), rgba=(1, 0, 0, 1))

    frozen = model.frozen
    liquid = glass.add("body", name="liquid")
    liquid.add(
        "inertial",
        pos=(0.0, 0.0, -frozen.L),
        mass=frozen.m,
        diaginertia=(frozen.I, frozen.I, 0.0),
    )

    pendulums, hinges_y, hinges_x = [], [], []
    point_inertia = POINT_MASS_GYRATION**2
    bob_scale = 0.01 / np.cbrt(max(model.masses))
    for i, (p, d) in enumerate(zip(model.pendulums, damping, strict=True), start=1):
        body = liquid.add("body", name=f"pendulum_{i}", pos=(0.0, 0.0, -p.L))
        hinge = {
            "type": "hinge",
            "damping": d,
            "armature": 0.0,
            "frictionloss": 0.0,
            "stiffness": 0.0,
        }
        hinges_y.append(body.add("joint", name=f"pendulum_{i}_y", axis=(0, 1, 0), **hinge))
        hinges_x.append(body.add("joint", name=f"pendulum_{i}_x", axis=(1, 0, 0), **hinge))
        body.add(
            "inertial",
            pos=(0.0, 0.0, -p.l),
            mass=p.m,
            diaginertia=(p.m * point_inertia,) * 3,
        )
        visual = {"contype": 0, "conaffinity": 0, "mass": 0.0, "group": 1}
        body.add(
            "geom",
            name=f"rod_{i}",
            type="capsule",
            fromto=(0, 0, 0, 0, 0, -p.l),
            size=(0.0008,),
            rgba=(0.3, 0.3, 0.3, 1),
            **visual,
        )
        body.add(
            "geom",
            name=f"bob_{i}",
            type="sphere",
            pos=(0.0, 0.0, -p.l),
            size=(max(0.002, bob_scale * np.cbrt(p.m)),),
            rgba=(0.1, 0.4, 0.9, 1),
            **visual,
        )
        pendulums.append(body)

    com = root.sensor.add("subtreecom", name="liquid_com", body=liquid)
    velocity = root.sensor.add("subtreelinvel", name="liquid_velocity", body=liquid)
    angular = root.sensor.add("subtreeangmom", name="liquid_angular_momentum", body=liquid)
    frame = {"objtype": "site", "objname": container_frame}
    position = root.sensor.add("framepos", name="container_position", **frame)
    orientation = root.sensor.add("framequat", name="container_orientation", **frame)
    return GlassPart(
        mjcf_model=root,
        model=model,
        options=options,
        glass=glass,
        liquid=liquid,
        pendulums=pendulums,
        hinges_y=hinges_y,
        hinges_x=hinges_x,
        container_frame=container_frame,
        com_sensor=com,
        velocity_sensor=velocity,
        angular_momentum_sensor=angular,
        position_sensor=position,
        orientation_sensor=orientation,
    )
