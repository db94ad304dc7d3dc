"""Build a robot's MJCF, scene and robot.toml from its published DH table, link dynamics and limits.

``python -m sloshtray.sim.robot.arm_generator`` rewrites ``assets/robots/NAME/`` for every arm of
:data:`~sloshtray.sim.robot.published_arms.ARMS`. One body per joint, its frame placed by the DH table so
that the flange site equals the DH forward kinematics (:mod:`~sloshtray.sim.robot.dh`) exactly:

- standard DH: body i is DH frame i−1 turned by θ_i; body i+1 sits at (a_i, 0, d_i) with Rx(α_i); the
  link's centre of mass and inertia, published in DH frame i, are moved into body i the same way;
- modified DH: body i is DH frame i; it sits at (a_{i−1}, 0, 0) + Rx(α_{i−1}) (0, 0, d_i) with
  Rx(α_{i−1}); the published inertial parameters are already in frame i.

The world is the DH base frame. Servos: ``general`` position servos (force = kp (ctrl − q) − kv q̇),
each joint a critically damped loop at :data:`SERVO_HZ` on its largest reflected inertia (the largest
diagonal entry of the joint-space inertia matrix, armature included, over seeded random joint vectors,
with 1 kg 0.24 m beyond the flange): kp = I ω², kv = 2 I ω. (The 0.24 m is the load the hand-built
UR3e was tuned for; its file said 0.12 m, but the payload body it added through MjSpec took its centre
of mass at its position again, 0.24 m out. Tuned for the farther load, each loop is critically damped
there and overdamped for the glass, which hangs nearer.) Links compensate their own weight through
the actuators (gravcomp, actuatorgravcomp), as the arms' controllers do; a payload is not compensated.
Each link is a capsule of its radius along its DH offset (visual, and collision in group 3); contacts are
excluded between neighbouring links, between link 1 and the world (the table it stands on) and between
the pairs that touch at home (structural overlaps); the glass has none, so MuJoCo sees a self-collision
or a link on the table, and nothing else.
"""

from __future__ import annotations

import itertools
import math
from pathlib import Path

import mujoco
import numpy as np

from sloshtray.resources import asset_path
from sloshtray.sim.robot.dh import DHTable, rotation_x
from sloshtray.sim.robot.published_arms import ARMS, ArmFacts

SERVO_HZ = 12.0
_GAIN_SAMPLES = 20000
_GAIN_SEED = 20261216
_PAYLOAD_KG = 1.0
_PAYLOAD_DISTANCE = 0.24  # [m] along the flange normal


def _numbers(values: np.ndarray | list[float], digits: int = 12) -> str:
    """Space-separated numbers; round-off below 1e-13 written as 0."""
    flat = np.asarray(values, dtype=float).ravel()
    return " ".join(f"{float(v) if abs(v) > 1e-13 else 0.0:.{digits}g}" for v in flat)


def _exact(values: np.ndarray | tuple[float, ...]) -> str:
    """Space-separated numbers, each the shortest text that reads back to the same float."""
    return " ".join(repr(float(v)) for v in np.asarray(values, dtype=float).ravel())


def _quat(rotation: np.ndarray) -> np.ndarray:
    quat = np.zeros(4)
    mujoco.mju_mat2Quat(quat, np.ascontiguousarray(rotation[:3, :3]).ravel())
    return quat


def body_placements(dh: DHTable) -> list[np.ndarray]:
    """Pose of each joint's body in its parent (4, 4), and last the flange site in the last body."""
    placements = []
    if dh.convention == "standard":
        placements.append(np.eye(4))
        for i in range(dh.joint_count):
            step = np.eye(4)
            step[:3, 3] = (dh.a[i], 0.0, dh.d[i])
            placements.append(step @ rotation_x(dh.alpha[i]))
        placements[-1] = placements[-1] @ dh.flange
    else:
        for i in range(dh.joint_count):
            step = rotation_x(dh.alpha[i])
            step[:3, 3] = (dh.a[i], 0.0, 0.0) + step[:3, :3] @ np.array([0.0, 0.0, dh.d[i]])
            placements.append(step)
        placements.append(dh.flange.copy())
    return placements


def _inertial_in_body(facts: ArmFacts, i: int) -> tuple[np.ndarray, np.ndarray]:
    """Centre of mass (3,) and full inertia (ixx iyy izz ixy ixz iyz) of link i in body i."""
    com, inertia = np.asarray(facts.coms[i], float), np.asarray(facts.inertias[i], float)
    tensor = np.array(
        [
            [inertia[0], inertia[3], inertia[4]],
            [inertia[3], inertia[1], inertia[5]],
            [inertia[4], inertia[5], inertia[2]],
        ]
    )
    if (
        facts.dh.convention == "standard"
    ):  # published in DH frame i = Tz(d_i) Tx(a_i) Rx(α_i) in body i
        frame = rotation_x(facts.dh.alpha[i])
        com = np.array([facts.dh.a[i], 0.0, facts.dh.d[i]]) + frame[:3, :3] @ com
        tensor = frame[:3, :3] @ tensor @ frame[:3, :3].T
    full = [tensor[0, 0], tensor[1, 1], tensor[2, 2], tensor[0, 1], tensor[0, 2], tensor[1, 2]]
    return com, np.array(full)


def _link_geoms(end: np.ndarray, radius: float) -> list[str]:
    """Visual and collision geometry of a link from its body origin to the next body's origin: a
    capsule of the link's radius, or a sphere (the joint housing) where the two origins coincide."""
    size = f'size="{radius:.3g}"'
    if np.linalg.norm(end) < 1e-6:
        shape = f'type="sphere" {size}'
    else:
        shape = f'fromto="0 0 0 {_numbers(end, 6)}" {size}'
    return [f'<geom class="visual" {shape}/>', f'<geom class="collision" {shape}/>']


def neighbour_pairs(facts: ArmFacts) -> list[tuple[str, str]]:
    """Body pairs whose contacts are excluded: each link with the next (the base first), and link 1
    with the world (it turns about the vertical axis through the base, its capsule on the table)."""
    bodies = ("base", *facts.links)
    return [("world", facts.links[0]), *itertools.pairwise(bodies)]


def touching_at_home(xml: str) -> list[tuple[str, str]]:
    """Body pairs of the arm whose collision capsules touch at home: structural (e.g. the UR10e's
    wrist 1 and wrist 3 capsules, 0.120 m of radii around a 0.11985 m offset), excluded too."""
    model = mujoco.MjModel.from_xml_string(xml)
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key("home").id)
    mujoco.mj_forward(model, data)
    pairs = {
        tuple(sorted(model.body(model.geom_bodyid[g]).name for g in (c.geom1, c.geom2)))
        for c in data.contact[: data.ncon]
    }
    return sorted(pairs)  # type: ignore[arg-type]


def arm_xml(
    facts: ArmFacts,
    kp: np.ndarray | None = None,
    kv: np.ndarray | None = None,
    excluded: list[tuple[str, str]] | None = None,
) -> str:
    """The robot MJCF (no floor); servo gains kp, kv per joint (default 1, 0: a draft to tune);
    contacts excluded between ``excluded`` body pairs (default :func:`neighbour_pairs`)."""
    n = facts.dh.joint_count
    excluded = neighbour_pairs(facts) if excluded is None else excluded
    kp = np.ones(n) if kp is None else kp
    kv = np.zeros(n) if kv is None else kv
    placements = body_placements(facts.dh)
    lines = [
        f'<mujoco model="{facts.name}">',
        "  <!--",
        f"    {facts.label}, generated by sloshtray.sim.robot.arm_generator from the published numbers",
        "    below (sloshtray/sim/robot/published_arms.py); do not edit, regenerate.",
        "",
        *[f"    {line}" for line in facts.sources.strip().splitlines()],
        "",
        f"    Servos: kp = I w^2, kv = 2 I w, w = 2 pi {SERVO_HZ:g} Hz, I = the joint's largest reflected",
        f"    inertia over {_GAIN_SAMPLES} seeded random joint vectors with {_PAYLOAD_KG:g} kg "
        f"{_PAYLOAD_DISTANCE:g} m beyond the flange.",
        "  -->",
        '  <compiler angle="radian" autolimits="true"/>',
        '  <option integrator="implicitfast" timestep="0.001"/>',
        "  <default>",
        f'    <default class="{facts.name}">',
        f'      <joint axis="0 0 1" armature="{facts.armature:g}" actuatorgravcomp="true"/>',
        '      <general gaintype="fixed" biastype="affine"/>',
        '      <default class="visual">',
        '        <geom type="capsule" contype="0" conaffinity="0" group="2" rgba="0.8 0.8 0.8 1"/>',
        "      </default>",
        "      <!-- Collision capsules (group 3) of the links' radii: they touch each other and the",
        "           table; the glass has no contacts. -->",
        '      <default class="collision">',
        '        <geom type="capsule" group="3" rgba="0.9 0.4 0.3 0.5"/>',
        "      </default>",
        "    </default>",
        "  </default>",
        "  <custom>",
        f"    <!-- Joint speed limits [rad/s], base to flange: {facts.speed_source} -->",
        f'    <numeric name="max_joint_speed" data="{_exact(facts.max_speed)}"/>',
        "  </custom>",
        "  <worldbody>",
        f'    <body name="base" childclass="{facts.name}">',
        f'      <inertial mass="{facts.base_mass:g}" pos="0 0 0" diaginertia="0.01 0.01 0.01"/>',
        *[
            f'      <geom class="{kind}" type="cylinder" size="{facts.radii[0] * 1.3:.3g} 0.02" '
            'pos="0 0 0.02"/>'
            for kind in ("visual", "collision")
        ],
    ]
    if np.linalg.norm(placements[0][:3, 3]) > 1e-6:  # modified DH: the column up to joint 1
        lines += [f"      {geom}" for geom in _link_geoms(placements[0][:3, 3], facts.radii[0])]
    indent = "      "
    for i in range(n):
        com, full = _inertial_in_body(facts, i)
        pos, quat = placements[i][:3, 3], _quat(placements[i])
        low, high = facts.ranges[i]
        lines += [
            f'{indent}<body name="{facts.links[i]}" pos="{_numbers(pos)}" quat="{_numbers(quat)}" '
            'gravcomp="1">',
            f'{indent}  <inertial mass="{facts.masses[i]:.12g}" pos="{_numbers(com)}" '
            f'fullinertia="{_numbers(full)}"/>',
            f'{indent}  <joint name="{facts.joints[i]}" range="{low!r} {high!r}" '
            f'actuatorfrcrange="-{facts.max_torque[i]:g} {facts.max_torque[i]:g}"/>',
            *[
                f"{indent}  {geom}"
                for geom in _link_geoms(placements[i + 1][:3, 3], facts.radii[i])
            ],
        ]
        indent += "  "
    flange = placements[-1]
    lines.append(
        f'{indent}<site name="attachment_site" pos="{_numbers(flange[:3, 3])}" '
        f'quat="{_numbers(_quat(flange))}" size="0.005" rgba="1 0 0 1" group="1"/>'
    )
    for _ in range(n + 1):
        indent = indent[:-2]
        lines.append(f"{indent}</body>")
    lines += ["  </worldbody>", "  <contact>"]
    lines += [f'    <exclude body1="{a}" body2="{b}"/>' for a, b in excluded]
    lines += ["  </contact>", "  <actuator>"]
    for i in range(n):
        limit = facts.max_torque[i]
        lines.append(
            f'    <general name="{facts.actuators[i]}" class="{facts.name}" joint="{facts.joints[i]}" '
            f'forcerange="-{limit:g} {limit:g}" ctrlrange="{_exact(facts.ranges[i])}" gainprm="{kp[i]:.4g}" biasprm="0 -{kp[i]:.4g} -{kv[i]:.4g}"/>'
        )
    home = _exact(facts.home)
    lines += [
        "  </actuator>",
        "  <keyframe>",
        f'    <key name="home" qpos="{home}" ctrl="{home}"/>',
        "  </keyframe>",
        "</mujoco>",
        "",
    ]
    return "\n".join(lines)


def servo_gains_for(facts: ArmFacts) -> tuple[np.ndarray, np.ndarray]:
    """kp, kv of the tuning rule of the module docstring."""
    spec = mujoco.MjSpec.from_string(arm_xml(facts))
    flange = spec.site("attachment_site")
    rotation = np.zeros(9)
    mujoco.mju_quat2Mat(rotation, flange.quat)
    payload = flange.pos + rotation.reshape(3, 3) @ np.array([0.0, 0.0, _PAYLOAD_DISTANCE])
    spec.body(facts.links[-1]).add_body(
        name="payload", pos=payload, ipos=[0.0, 0.0, 0.0], mass=_PAYLOAD_KG, inertia=[1e-4] * 3
    )
    model = spec.compile()
    data = mujoco.MjData(model)
    rng = np.random.default_rng(_GAIN_SEED)
    n = model.nv
    mass_matrix = np.zeros((n, n))
    largest = np.zeros(n)
    for _ in range(_GAIN_SAMPLES):
        data.qpos[:] = rng.uniform(model.jnt_range[:, 0], model.jnt_range[:, 1])
        mujoco.mj_forward(model, data)
        mujoco.mj_fullM(model, data, mass_matrix)
        largest = np.maximum(largest, np.diag(mass_matrix))
    omega = 2 * math.pi * SERVO_HZ
    return largest * omega**2, 2 * largest * omega


def scene_xml(facts: ArmFacts) -> str:
    """The arm on a table (top at z = 0, under the base and the default task line), floor and lights.

    The table collides with the arm's collision capsules (link 1 excepted, see :func:`neighbour_pairs`).
    """
    middle = np.asarray(facts.task_start[:2]) + 0.225 * np.asarray(facts.task_direction)
    half = max(0.45, float(np.abs(middle).max()) + 0.3)
    return f"""<mujoco model="{facts.name} scene">
  <!-- The {facts.label} on a table: the base is the world origin, the table top the plane z = 0. -->
  <include file="{facts.name}.xml"/>
  <statistic center="{_numbers(middle, 3)} 0.2" extent="{2 * half:.3g}"/>
  <visual>
    <headlight diffuse="0.6 0.6 0.6" ambient="0.1 0.1 0.1" specular="0 0 0"/>
    <global azimuth="120" elevation="-20" offwidth="1280" offheight="720"/>
  </visual>
  <worldbody>
    <light name="top" pos="0 0 2" dir="0 0 -1" type="directional"/>
    <geom name="floor" pos="0 0 -0.75" size="0 0 0.05" type="plane" rgba="0.2 0.3 0.4 1"/>
    <geom name="tabletop" type="box" size="{half:.3g} {half:.3g} 0.015" pos="{_numbers(middle, 3)} -0.015"
        rgba="0.55 0.42 0.3 1"/>
  </worldbody>
</mujoco>
"""


def robot_toml(facts: ArmFacts) -> str:
    """robot.toml: what the testbed needs beyond the MJCF (see description.py)."""
    dh = facts.dh
    flange_d = float(dh.flange[2, 3])
    flange_rz = float(math.atan2(dh.flange[1, 0], dh.flange[0, 0]))
    lines = [
        f"# The {facts.label} as sloshtray drives it, generated by sloshtray.sim.robot.arm_generator.",
        f'name = "{facts.name}"',
        f'label = "{facts.label}"',
        f'controller = "{facts.controller}"',
        f'mjcf = "{facts.name}.xml"',
        'scene = "scene.xml"',
        'flange_site = "attachment_site"',
        "",
        "# The default task line: container origin at the start, base frame [m]; horizontal direction.",
        "[task]",
        f"start_m = [{', '.join(f'{v:g}' for v in facts.task_start)}]",
        f"direction = [{', '.join(f'{v:g}' for v in facts.task_direction)}]",
        "",
        f"# {dh.convention} DH [{facts.dh_source}]; the flange site must equal it at any joint vector.",
        "[dh]",
        f'convention = "{dh.convention}"',
        f"a_m = [{', '.join(repr(float(v)) for v in dh.a)}]",
        f"d_m = [{', '.join(repr(float(v)) for v in dh.d)}]",
        f"alpha_rad = [{', '.join(repr(float(v)) for v in dh.alpha)}]",
    ]
    if flange_d:
        lines.append(f"flange_d_m = {flange_d!r}")
    if flange_rz:
        lines.append(f"flange_rz_rad = {flange_rz!r}")
    return "\n".join(lines) + "\n"


def write_arm(facts: ArmFacts, folder: Path) -> None:
    """Write NAME.xml (gains tuned), scene.xml and robot.toml into ``folder``."""
    folder.mkdir(parents=True, exist_ok=True)
    kp, kv = servo_gains_for(facts)
    neighbours = neighbour_pairs(facts)
    excluded = neighbours + [p for p in touching_at_home(arm_xml(facts)) if p not in neighbours]
    (folder / f"{facts.name}.xml").write_text(arm_xml(facts, kp, kv, excluded))
    (folder / "scene.xml").write_text(scene_xml(facts))
    (folder / "robot.toml").write_text(robot_toml(facts))


def main() -> None:
    """Regenerate every generated arm in the installed assets."""
    for facts in ARMS:
        write_arm(facts, asset_path("robots", facts.name))
        print(f"wrote assets/robots/{facts.name}/")


if __name__ == "__main__":
    main()
