"""The episode's world: the robot's scene with the glass-and-liquid part attached at its flange.

Composed with dm_control's ``mjcf`` (``attachment_site.attach(part)`` scopes the part's names as
``glass/...``) and compiled once; state is read and written through ``physics.bind(element)``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from dm_control import mjcf

from sloshtray.errors import InputError
from sloshtray.sim.episode.contacts import ContactPairs, arm_pairs
from sloshtray.sim.episode.glass_part import GlassPart
from sloshtray.sim.robot.description import RobotDescription, load_robot


@dataclass
class Scene:
    """Compiled robot + glass, with handles to the robot's joints and servos and to the glass part."""

    mjcf_model: mjcf.RootElement
    physics: mjcf.Physics
    part: GlassPart
    joints: list[mjcf.Element]
    actuators: list[mjcf.Element]
    torque_sensors: list[
        mjcf.Element
    ]  # whole actuator torque at each joint, gravcomp included [N m]
    robot: RobotDescription
    contact_pairs: ContactPairs  # the arm's geom pairs that can touch (itself, the table)

    def set_joint_positions(self, q: np.ndarray) -> None:
        """Put the robot at joints q (n,) [rad] at rest, servos holding there, the liquid at rest."""
        physics = self.physics
        physics.reset()
        physics.bind(self.joints).qpos = q
        physics.bind(self.actuators).ctrl = q
        physics.forward()


def build_scene(
    part: GlassPart, physics_rate: float, robot: RobotDescription | None = None
) -> Scene:
    """The robot's scene with ``part`` attached at its flange site; timestep 1/physics_rate [s].

    Gravity is the pendulum model's g, so the liquid bodies and the model agree. Collision detection
    is off: the arm's contacts are found after the physics, from its states
    (:mod:`~sloshtray.sim.episode.contacts`).
    """
    if not (np.isfinite(physics_rate) and physics_rate > 0):
        raise InputError(f"--physics-rate must be a positive rate in Hz, got {physics_rate!r}")
    robot = robot or load_robot()
    scene = mjcf.from_path(str(robot.scene_path))
    scene.option.timestep = 1.0 / physics_rate
    scene.option.gravity = (0.0, 0.0, -part.model.g)
    scene.find("site", robot.flange_site).attach(part.mjcf_model)
    actuators = [scene.find("actuator", name) for name in robot.actuators]
    joints = [scene.find("joint", name) for name in robot.joints]
    # The whole torque at each joint (qfrc_actuator): the servo force plus the gravity compensation
    # that the actuators deliver (actuatorgravcomp), the load the joint's torque limit bounds.
    torque_sensors = [
        scene.sensor.add("jointactuatorfrc", name=f"{name}_torque", joint=joint)
        for name, joint in zip(robot.actuators, joints, strict=True)
    ]
    # No collision detection in the physics: the contacts module checks the states afterwards.
    scene.option.flag.contact = "disable"
    physics = mjcf.Physics.from_mjcf_model(scene)
    # The arm's subtree (the glass on it has no contacts): its geom pairs that can touch.
    arm = joints[0].parent
    while arm.parent.tag != "worldbody":
        arm = arm.parent
    pairs = arm_pairs(physics.model.ptr, int(physics.bind(arm).element_id))
    return Scene(
        mjcf_model=scene,
        physics=physics,
        part=part,
        joints=joints,
        actuators=actuators,
        torque_sensors=torque_sensors,
        robot=robot,
        contact_pairs=pairs,
    )
