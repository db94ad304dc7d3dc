"""The one forward-kinematics helper (chain_kinematics.frame_poses) against mj_kinematics row by row,
on a chain with every case it handles: hinges and slides, two joints in one body, joints off the
body origin, a nonzero qpos0, frames offset in their bodies, repeated rows; and a ball joint, which
it poses by mj_kinematics itself."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from sloshtray.sim.robot.chain_kinematics import frame_poses

CHAIN = """
<mujoco>
  <worldbody>
    <geom name="floor" type="plane" size="1 1 0.1" pos="0 0 -0.2"/>
    <body name="base" pos="0.1 0.2 0.3" quat="0.9 0.1 0.3 0.2">
      <joint name="lift" type="slide" axis="0.2 0.1 1" ref="0.05"/>
      <geom type="capsule" size="0.02 0.1" pos="0.01 0 0.05"/>
      <body name="upper" pos="0 0.1 0.2" euler="10 20 30">
        <joint name="yaw" type="hinge" axis="0 0 1" pos="0.03 0 0" ref="0.4"/>
        <joint name="pitch" type="hinge" axis="0 1 1" pos="0 0.02 0.01"/>
        <geom type="box" size="0.02 0.03 0.04" pos="0 0.05 0" euler="5 0 15"/>
        <body name="tip" pos="0.2 0 0">
          <joint name="slide" type="slide" axis="1 0 0"/>
          <SOCKET/>
          <geom type="sphere" size="0.01"/>
          <site name="tool" pos="0.01 0.02 0.03" euler="30 40 50"/>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>
"""


@pytest.mark.parametrize(
    "socket", ["", '<body pos="0 0 0.1"><joint type="ball"/><geom size="0.01"/></body>']
)
def test_frame_poses_match_mj_kinematics(socket: str) -> None:
    model = mujoco.MjModel.from_xml_string(CHAIN.replace("<SOCKET/>", socket))
    rng = np.random.default_rng(3)
    q = np.tile(model.qpos0, (12, 1))
    q[:, :4] += rng.uniform(-1.5, 1.5, (12, 4))
    q[4:8] = q[4]  # a hold: equal rows
    data = mujoco.MjData(model)
    for kind, count, position, rotation in [
        (mujoco.mjtObj.mjOBJ_BODY, model.nbody, "xpos", "xmat"),
        (mujoco.mjtObj.mjOBJ_GEOM, model.ngeom, "geom_xpos", "geom_xmat"),
        (mujoco.mjtObj.mjOBJ_SITE, model.nsite, "site_xpos", "site_xmat"),
    ]:
        ids = np.arange(count)[::-1]  # in any order
        positions, rotations = frame_poses(model, kind, ids, q)
        assert positions.shape == (12, count, 3) and rotations.shape == (12, count, 3, 3)
        for k, row in enumerate(q):
            data.qpos[:] = row
            mujoco.mj_kinematics(model, data)
            np.testing.assert_allclose(positions[k], getattr(data, position)[ids], atol=1e-14)
            expected = getattr(data, rotation)[ids].reshape(-1, 3, 3)
            np.testing.assert_allclose(rotations[k], expected, atol=1e-14)
