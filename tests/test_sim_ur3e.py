"""The UR3e MJCF against the published facts: DH forward kinematics, limits, keyframe, servos."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest
from dm_control import mjcf

from sloshtray.sim.robot import dh
from sloshtray.sim.robot.description import SPEED_LIMIT_NUMERIC, load_robot
from sloshtray.sim.robot.dh import dh_transform
from sloshtray.sim.robot.published_arms import UR_LINKS
from sloshtray.sim.robot.servo import servo_gains

UR3E = load_robot("ur3e")
assert UR3E.dh is not None
JOINT_NAMES, ACTUATOR_NAMES, ATTACHMENT_SITE = UR3E.joints, UR3E.actuators, UR3E.flange_site
DH_A, DH_D, DH_ALPHA = UR3E.dh.a, UR3E.dh.d, UR3E.dh.alpha
MAX_JOINT_SPEED = UR3E.max_speed


def forward_kinematics(q: np.ndarray) -> np.ndarray:
    """UR's published DH T_06 [UR-DH] at joints q."""
    assert UR3E.dh is not None
    return dh.forward_kinematics(UR3E.dh, q)


# Menagerie universal_robots_ur5e/ur5e.xml keyframe "home", as written there.
MENAGERIE_HOME = np.array([-1.5708, -1.5708, 1.5708, -1.5708, -1.5708, 0.0])


# [UR-DH] link centres of mass in DH frame i (UR3E.md), links 1..6.
DH_CENTRES_OF_MASS = np.array(
    [[0, -0.02, 0], [0.13, 0, 0.1157], [0.05, 0, 0.0238], [0, 0, 0.01], [0, 0, 0.01], [0, 0, -0.02]]
)


@pytest.fixture(scope="module")
def model() -> mujoco.MjModel:
    return mujoco.MjModel.from_xml_path(str(UR3E.mjcf_path))


def test_flange_site_is_dh_frame_6(model: mujoco.MjModel) -> None:
    data = mujoco.MjData(model)
    site = model.site(ATTACHMENT_SITE).id
    rng = np.random.default_rng(20261213)
    worst = 0.0
    for _ in range(200):
        q = rng.uniform(model.jnt_range[:, 0], model.jnt_range[:, 1])
        data.qpos[:] = q
        mujoco.mj_kinematics(model, data)
        expected = forward_kinematics(q)
        worst = max(
            worst,
            np.abs(data.site_xpos[site] - expected[:3, 3]).max(),
            np.abs(data.site_xmat[site].reshape(3, 3) - expected[:3, :3]).max(),
        )
    assert worst < 1e-9


def test_centres_of_mass_are_the_published_ones(model: mujoco.MjModel) -> None:
    """Each link's centre of mass, given by UR in DH frame i, lands where the DH chain puts it."""
    data = mujoco.MjData(model)
    rng = np.random.default_rng(5)
    for _ in range(20):
        q = rng.uniform(-np.pi, np.pi, 6)
        data.qpos[:] = q
        mujoco.mj_kinematics(model, data)
        frame = np.eye(4)
        for i, body in enumerate(UR_LINKS):
            frame = frame @ dh_transform(q[i], DH_D[i], DH_A[i], DH_ALPHA[i])
            expected = frame @ np.append(DH_CENTRES_OF_MASS[i], 1.0)
            np.testing.assert_allclose(data.body(body).xipos, expected[:3], atol=1e-12)


def test_dh_zero_pose_is_the_published_straight_arm() -> None:
    # UR zero pose: arm stretched along -x of the base, flange d1 - d5 high, a2 + a3 out, d4 + d6 aside.
    pose = forward_kinematics(np.zeros(6))
    np.testing.assert_allclose(pose[:3, 3], [-0.45675, -0.22315, 0.0665], atol=1e-12)
    assert np.hypot(0.24355 + 0.2132, 0.13105 + 0.0921) == pytest.approx(0.508, abs=5e-4)
    np.testing.assert_allclose(
        dh_transform(0.3, 0.0, 0.0, 0.0)[:2, :2],
        [[np.cos(0.3), -np.sin(0.3)], [np.sin(0.3), np.cos(0.3)]],
    )


def test_names_limits_and_keyframe(model: mujoco.MjModel) -> None:
    assert [model.joint(i).name for i in range(model.njnt)] == list(JOINT_NAMES)
    assert [model.actuator(i).name for i in range(model.nu)] == list(ACTUATOR_NAMES)
    two_pi = 2 * np.pi
    expected_range = np.array([two_pi, two_pi, np.pi, two_pi, two_pi, two_pi])
    np.testing.assert_allclose(
        model.jnt_range, np.column_stack([-expected_range, expected_range]), rtol=0, atol=1e-12
    )
    assert model.jnt_limited.all()
    np.testing.assert_allclose(model.numeric(SPEED_LIMIT_NUMERIC).data, MAX_JOINT_SPEED, atol=1e-12)
    np.testing.assert_allclose(MAX_JOINT_SPEED, np.radians([180, 180, 180, 360, 360, 360]))
    np.testing.assert_allclose(model.key("home").qpos, MENAGERIE_HOME, atol=5e-5)
    np.testing.assert_allclose(model.key("home").ctrl, MENAGERIE_HOME, atol=5e-5)
    np.testing.assert_allclose(model.actuator_forcerange[:, 1], [54, 54, 28, 9, 9, 9])
    assert model.opt.integrator == mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    # Published masses [UR-DH] and the ROS2 base mass.
    assert model.body_mass.sum() == pytest.approx(
        2.0 + 1.98 + 3.4445 + 1.437 + 0.871 + 0.805 + 0.261
    )


def test_servos_are_critically_damped_with_a_payload(model: mujoco.MjModel) -> None:
    """The tuning rule of the MJCF: kp = I w^2, kv = 2 I w with I the largest reflected inertia.

    Checked on random joint vectors with 1 kg 0.24 m beyond the flange (the generator's tuning load):
    every joint loop has a damping ratio kv / (2 sqrt(kp M_ii)) of at least 1 (no overshoot) and a
    bandwidth sqrt(kp / M_ii) of at least 2π·11 Hz.
    """
    spec = mujoco.MjSpec.from_file(str(UR3E.mjcf_path))
    flange = spec.site(ATTACHMENT_SITE)
    rotation = np.zeros(9)
    mujoco.mju_quat2Mat(rotation, flange.quat)
    spec.body("wrist_3_link").add_body(
        name="payload",
        pos=flange.pos + rotation.reshape(3, 3) @ [0.0, 0.0, 0.24],
        ipos=[0.0, 0.0, 0.0],  # MjSpec would otherwise put the centre of mass at pos again
        mass=1.0,
        inertia=[1e-4] * 3,
    )
    loaded = spec.compile()
    data = mujoco.MjData(loaded)
    payload = loaded.body("payload").id
    kp, kv = servo_gains(loaded, np.arange(6))
    np.testing.assert_array_equal(kp, -loaded.actuator_biasprm[:, 1])
    inertia = np.zeros((6, 6))
    rng = np.random.default_rng(7)
    for k in range(500):
        data.qpos[:] = rng.uniform(-np.pi, np.pi, 6)
        mujoco.mj_forward(loaded, data)
        if k < 5:  # the load is where the rule says
            flange_pose = forward_kinematics(data.qpos)
            expected = flange_pose[:3, 3] + 0.24 * flange_pose[:3, 2]
            np.testing.assert_allclose(data.xipos[payload], expected, atol=1e-12)
        mujoco.mj_fullM(loaded, data, inertia)
        reflected = np.diag(inertia)
        assert np.all(kv / (2 * np.sqrt(kp * reflected)) >= 0.99)
        assert np.all(np.sqrt(kp / reflected) >= 2 * np.pi * 11)


def test_scene_and_dm_control_attachment() -> None:
    arena = mjcf.from_path(str(UR3E.scene_path))
    part = mjcf.RootElement(model="part")
    part.worldbody.add("body", name="tip", pos=[0, 0, 0.12]).add(
        "geom", type="sphere", size=[0.01], mass=0.1, contype=0, conaffinity=0
    )
    arena.find("site", ATTACHMENT_SITE).attach(part)
    physics = mjcf.Physics.from_mjcf_model(arena)
    joints = physics.bind([arena.find("joint", name) for name in JOINT_NAMES])
    joints.qpos = np.zeros(6)
    physics.forward()
    expected = forward_kinematics(np.zeros(6)) @ np.array([0.0, 0.0, 0.12, 1.0])
    np.testing.assert_allclose(physics.named.data.xpos["part/tip"], expected[:3], atol=1e-12)
    # The robot stands on the table top (z = 0) and touches nothing at home.
    assert (
        physics.named.model.geom_pos["tabletop"][2] + physics.named.model.geom_size["tabletop"][2]
        == 0.0
    )
    physics.data.qpos[:6] = physics.model.key_qpos[0][:6]
    physics.forward()
    assert physics.data.ncon == 0
