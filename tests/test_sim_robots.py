"""Every bundled arm against its published DH kinematics, and its description against its MJCF."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from sloshtray.sim.robot import dh
from sloshtray.sim.robot.description import bundled_robots, load_robot


@pytest.mark.parametrize("name", bundled_robots())
def test_flange_site_is_the_published_forward_kinematics(name: str) -> None:
    robot = load_robot(name)
    assert robot.dh is not None and robot.dh.joint_count == robot.joint_count
    model = mujoco.MjModel.from_xml_path(str(robot.mjcf_path))
    data = mujoco.MjData(model)
    site = model.site(robot.flange_site).id
    addresses = [model.joint(j).qposadr[0] for j in robot.joints]
    rng = np.random.default_rng(14)
    worst = 0.0
    for _ in range(100):
        q = rng.uniform(model.jnt_range[:, 0], model.jnt_range[:, 1])
        data.qpos[addresses] = q
        mujoco.mj_kinematics(model, data)
        expected = dh.forward_kinematics(robot.dh, q)
        worst = max(
            worst,
            np.abs(data.site_xpos[site] - expected[:3, 3]).max(),
            np.abs(data.site_xmat[site].reshape(3, 3) - expected[:3, :3]).max(),
        )
    assert worst < 1e-9, worst


@pytest.mark.parametrize("name", bundled_robots())
def test_home_points_the_flange_down(name: str) -> None:
    """The glass hangs below a downward flange at home (the default tool mount)."""
    robot = load_robot(name)
    assert robot.dh is not None
    assert dh.forward_kinematics(robot.dh, robot.home)[2, 2] == pytest.approx(-1.0, abs=1e-9)


@pytest.mark.parametrize("name", bundled_robots())
def test_collision_capsules_see_the_table_and_the_arm_itself(name: str) -> None:
    """No contact at home; the shoulder turned down into the table, or the elbow folded onto the
    upper arm, gives one (between the arm and the tabletop, or two non-neighbouring links)."""
    robot = load_robot(name)
    model = mujoco.MjModel.from_xml_path(str(robot.scene_path))
    data = mujoco.MjData(model)
    addresses = [model.joint(j).qposadr[0] for j in robot.joints]

    def contacts(q: np.ndarray) -> set[tuple[str, str]]:
        data.qpos[addresses] = q
        mujoco.mj_kinematics(model, data)
        mujoco.mj_collision(model, data)
        pairs = set()
        for contact in data.contact[: data.ncon]:
            geoms = (contact.geom1, contact.geom2)
            names = [model.geom(g).name or model.body(model.geom_bodyid[g]).name for g in geoms]
            pairs.add(tuple(sorted(names)))
        return pairs

    assert contacts(robot.home) == set()
    rng = np.random.default_rng(14)
    found = set()
    for _ in range(40):
        found |= contacts(rng.uniform(model.jnt_range[addresses, 0], model.jnt_range[addresses, 1]))
    assert any("tabletop" in pair for pair in found)
    assert any("tabletop" not in pair for pair in found)  # a self-collision
    # Of the arm's geoms only the collision capsules (group 3) touch anything; the visuals do not.
    arm = [g for g in range(model.ngeom) if model.geom_bodyid[g] != 0]
    assert all((model.geom_group[g] == 3) == bool(model.geom_contype[g]) for g in arm)
