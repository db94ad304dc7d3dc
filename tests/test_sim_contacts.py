"""The arm's contact check against MuJoCo's own collision detection, and the episode's exit 3.

The episode's physics runs without collision detection; the contacts of the arm's capsules (with
each other, the table) are found afterwards from the bodies' poses (sim.episode.contacts). The
reference is MuJoCo's collision pipeline (broad phase, filter, narrow phase) on the same
configurations: the same geom pairs must touch.
"""

from __future__ import annotations

import json

import mujoco
import numpy as np
import pytest

from sloshtray.sim.cli import main
from sloshtray.sim.episode.contacts import arm_pairs, touching
from sloshtray.sim.robot.description import bundled_robots, load_robot


def _scene(name: str) -> tuple[mujoco.MjModel, list[int], int]:
    """The robot's scene, its joints' qpos addresses and the arm's base body."""
    robot = load_robot(name)
    model = mujoco.MjModel.from_xml_path(str(robot.scene_path))
    addresses = [int(model.joint(j).qposadr[0]) for j in robot.joints]
    base = int(model.joint(robot.joints[0]).bodyid[0])
    while model.body_parentid[base] != 0:
        base = int(model.body_parentid[base])
    return model, addresses, base


def _states(model, addresses, rows):
    """Joint states (n, nq) of the arm's joint rows, and MuJoCo's touching geom pairs at each."""
    data = mujoco.MjData(model)
    qpos = np.tile(model.qpos0, (len(rows), 1))
    qpos[:, addresses] = rows
    mujoco_pairs = []
    for row in qpos:
        data.qpos[:] = row
        mujoco.mj_kinematics(model, data)
        mujoco.mj_collision(model, data)
        contacts = data.contact[: data.ncon]
        mujoco_pairs.append({tuple(sorted((int(c.geom1), int(c.geom2)))) for c in contacts})
    return qpos, mujoco_pairs


def _keys(pairs) -> list[tuple[int, int]]:
    """The pairs as sorted geom id tuples, MuJoCo's contact order aside."""
    return [
        tuple(sorted(p)) for p in zip(pairs.segment.tolist(), pairs.other.tolist(), strict=True)
    ]


@pytest.mark.parametrize("name", bundled_robots())
def test_the_touching_pairs_are_mujocos_at_random_configurations(name: str) -> None:
    """At random joint angles (most of which fold the arm into itself or the table) the check finds
    exactly the geom pairs MuJoCo's collision detection finds, and nothing MuJoCo filters out."""
    model, addresses, base = _scene(name)
    pairs = arm_pairs(model, base)
    rng = np.random.default_rng(15)
    low, high = model.jnt_range[addresses].T
    qpos, expected = _states(model, addresses, rng.uniform(low, high, (150, len(addresses))))
    found = touching(model, pairs, qpos, stride=1)
    keys = _keys(pairs)
    measured = [{keys[p] for p in np.flatnonzero(row)} for row in found]
    assert sum(bool(row) for row in expected) > 10  # the sample touches often
    assert measured == expected


def test_the_strided_check_finds_every_touching_row() -> None:
    """Along a continuous joint path into the table and through the arm itself, measuring every
    tenth row first (with the motion bound) finds the same rows as measuring every row."""
    model, addresses, base = _scene("ur3e")
    pairs = arm_pairs(model, base)
    robot = load_robot("ur3e")
    folded = np.array(robot.home) + np.array([0.0, 1.6, 2.6, 0.0, 0.0, 0.0])
    qpos, expected = _states(model, addresses, np.linspace(robot.home, folded, 601))
    every = touching(model, pairs, qpos, stride=1)
    strided = touching(model, pairs, qpos, stride=10)
    assert 0 < every.any(axis=1).sum() < qpos.shape[0]
    np.testing.assert_array_equal(strided, every)
    keys = _keys(pairs)
    assert [{keys[p] for p in np.flatnonzero(row)} for row in every] == expected


def test_an_episode_whose_arm_touches_the_table_exits_3_with_one_sentence(tmp_path, capsys):
    """The Martini move 15 cm below the tabletop (the glass has no collision geoms): the last wrist
    link is in the tabletop throughout; the episode runs, writes its record and fails with exit 3
    and the sentence that names the contact."""
    record = tmp_path / "touch.json"
    status = main(["episode", "martini", "--start=-0.225,0.3,-0.15", "--json", str(record)])
    assert status == 3
    assert "touched itself or the table" in capsys.readouterr().err
    record = json.loads(record.read_text())
    assert record["arm_contact_seconds"] > 0.99 * record["sim_seconds"]
