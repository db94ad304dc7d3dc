"""mink IK tracking of the UR3e and the position servos following it, against independent references.

The IK's achieved tool poses are checked with the numpy DH forward kinematics (not MuJoCo), the joint
speeds against the UR3e limits, and the physics (MuJoCo position servos with a payload the controller
does not know) against the IK's reference flange path.
"""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from sloshtray.errors import InputError
from sloshtray.rotations import rotation_angle
from sloshtray.sim.episode.resampling import resample, resample_rotations
from sloshtray.sim.episode.run import reference_errors
from sloshtray.sim.robot import dh
from sloshtray.sim.robot.description import bundled_robots, load_robot
from sloshtray.sim.robot.ik_model import build_ik_model
from sloshtray.sim.robot.ik_start import solve_start_configuration
from sloshtray.sim.robot.ik_tracker import track_tool_trajectory
from sloshtray.sim.robot.joint_trajectory import JointTrajectory, tool_poses
from sloshtray.sim.robot.servo import feedforward_ctrl, servo_gains
from sloshtray.sim.robot.spline_ik import SplineBound, track_with_spline
from sloshtray.sim.robot.workspace import (
    DEFAULT_TOOL_POSITION,
    DEFAULT_TOOL_ROTATION,
    TaskPlacement,
    check_reachable,
    default_placement,
)

UR3E = load_robot("ur3e")
ATTACHMENT_SITE, HOME, JOINT_NAMES, MAX_JOINT_SPEED = (
    UR3E.flange_site,
    UR3E.home,
    UR3E.joints,
    UR3E.max_speed,
)
RATE_HZ = 500.0
DT = 1.0 / RATE_HZ
TOOL = np.eye(4)


def forward_kinematics(q: np.ndarray) -> np.ndarray:
    """UR's published DH T_06 at joints q (the independent reference of the IK)."""
    assert UR3E.dh is not None
    return dh.forward_kinematics(UR3E.dh, q)


TOOL[:3, :3] = DEFAULT_TOOL_ROTATION
TOOL[:3, 3] = DEFAULT_TOOL_POSITION


def quintic_line(placement: TaskPlacement, duration: float) -> tuple[np.ndarray, np.ndarray]:
    """Rest-to-rest 5th-order polynomial along the placement's line, sampled at RATE_HZ."""
    s = np.linspace(0.0, 1.0, round(duration * RATE_HZ) + 1)
    return placement.poses(placement.distance * (10 * s**3 - 15 * s**4 + 6 * s**5), 0.0 * s)


@pytest.fixture(scope="module")
def ik_model() -> mujoco.MjModel:
    return build_ik_model(DEFAULT_TOOL_POSITION, DEFAULT_TOOL_ROTATION)


@pytest.fixture(scope="module")
def line() -> tuple[np.ndarray, np.ndarray]:
    return quintic_line(default_placement(), 1.6)


@pytest.fixture(scope="module")
def trajectory(ik_model: mujoco.MjModel, line: tuple[np.ndarray, np.ndarray]) -> JointTrajectory:
    positions, rotations = line
    return track_tool_trajectory(ik_model, positions, rotations, DT, HOME)


def test_ik_tracks_the_default_line(
    trajectory: JointTrajectory, line: tuple[np.ndarray, np.ndarray]
) -> None:
    positions, rotations = line
    assert trajectory.q.shape == (positions.shape[0], 6)
    # Independent reference: the DH forward kinematics of the IK's joints, with the rigid tool offset.
    tool_poses = np.array([forward_kinematics(q) @ TOOL for q in trajectory.q])
    position_error = np.linalg.norm(tool_poses[:, :3, 3] - positions, axis=1).max()
    orientation_error = max(
        rotation_angle(pose[:3, :3], target)
        for pose, target in zip(tool_poses, rotations, strict=True)
    )
    assert position_error < 1e-6
    assert orientation_error < 1e-5
    assert trajectory.max_position_error < 1e-6
    assert trajectory.max_orientation_error < 1e-5
    # The glass axis is vertical: the flange points straight down all along the line.
    np.testing.assert_allclose(
        tool_poses[:, :3, 2], np.tile([0.0, 0.0, 1.0], (len(tool_poses), 1)), atol=1e-6
    )


def test_ik_tracks_a_pitching_container(ik_model: mujoco.MjModel) -> None:
    """Position and pitch together (the tray planner's output): the container tilts about its y axis,
    the pitch axis stays horizontal, and DH says the tool follows."""
    placement = default_placement()
    s = np.linspace(0.0, 1.0, round(1.6 * RATE_HZ) + 1)
    pitch = 0.3 * np.sin(np.pi * s) ** 2
    positions, rotations = placement.poses(
        placement.distance * (10 * s**3 - 15 * s**4 + 6 * s**5), pitch
    )
    # Pitch about +y tilts the container axis towards +x (the motion direction) by the pitch angle.
    np.testing.assert_allclose(rotations[:, :, 2] @ placement.direction, np.sin(pitch), atol=1e-15)
    trajectory = track_tool_trajectory(ik_model, positions, rotations, DT, HOME)
    tool_poses = np.array([forward_kinematics(q) @ TOOL for q in trajectory.q])
    assert np.linalg.norm(tool_poses[:, :3, 3] - positions, axis=1).max() < 1e-6
    assert (
        max(rotation_angle(a[:3, :3], b) for a, b in zip(tool_poses, rotations, strict=True)) < 1e-5
    )
    np.testing.assert_allclose(tool_poses[:, 2, 1], 0.0, atol=1e-6)  # pitch axis horizontal
    assert trajectory.peak_speed_ratio.max() < 1.0


def test_spline_ik_matches_full_rate_ik_to_its_bound(
    ik_model: mujoco.MjModel, trajectory: JointTrajectory, line: tuple[np.ndarray, np.ndarray]
) -> None:
    """mink at every 16th sample and a quintic spline against mink at every sample: the spline's tool
    poses (checked by the DH forward kinematics, not MuJoCo) within the bound, the joints within what
    the bound allows, and a hold after the move stands still exactly."""
    positions, rotations = line
    hold = 100
    positions = np.vstack([positions, np.repeat(positions[-1:], hold, axis=0)])
    rotations = np.concatenate([rotations, np.repeat(rotations[-1:], hold, axis=0)])
    bound = SplineBound()
    spline = track_with_spline(ik_model, positions, rotations, DT, HOME, bound)
    tool_poses = np.array([forward_kinematics(q) @ TOOL for q in spline.q])
    assert np.linalg.norm(tool_poses[:, :3, 3] - positions, axis=1).max() < bound.position
    assert (
        max(rotation_angle(a[:3, :3], b) for a, b in zip(tool_poses, rotations, strict=True))
        < bound.orientation
    )
    assert spline.max_position_error < bound.position
    # 1e-8 m at ~0.3 m arm lengths: the joints agree with the full-rate IK to ~1e-7 rad.
    moving = trajectory.q.shape[0]
    assert np.abs(spline.q[:moving] - trajectory.q).max() < 2e-7
    np.testing.assert_allclose(spline.qd[:moving], trajectory.qd, atol=2e-5)
    assert np.all(spline.q[moving:] == spline.q[moving])
    # A bound the spline cannot meet: the full-rate tracker takes over (on the first 0.4 s).
    impossible = SplineBound(position=1e-13, stride=2)
    exact = track_with_spline(ik_model, positions[:200], rotations[:200], DT, HOME, impossible)
    np.testing.assert_array_equal(exact.q, trajectory.q[:200])


def test_ik_respects_the_speed_limits_per_sample(trajectory: JointTrajectory) -> None:
    steps = np.abs(np.diff(trajectory.q, axis=0)) / DT
    assert np.all(steps <= MAX_JOINT_SPEED * (1 + 1e-9))
    np.testing.assert_allclose(
        trajectory.peak_speed_ratio, np.abs(trajectory.qd).max(axis=0) / MAX_JOINT_SPEED
    )
    assert 0.3 < trajectory.peak_speed_ratio.max() < 1.0
    # Rest to rest: the joints start and end at rest.
    assert np.abs(trajectory.qd[[0, -1]]).max() < 1e-3


def test_start_configuration_converges_on_the_seed_branch(ik_model: mujoco.MjModel) -> None:
    placement = default_placement()
    q = solve_start_configuration(ik_model, placement.start, placement.rotation, HOME)
    pose = forward_kinematics(q) @ TOOL
    assert np.linalg.norm(pose[:3, 3] - placement.start) < 1e-9
    assert rotation_angle(pose[:3, :3], placement.rotation) < 1e-8
    assert np.abs(q - HOME).max() < 1.0  # same elbow-up, wrist-down configuration as home
    np.testing.assert_allclose(check_reachable(placement), q, atol=1e-5)
    # A seed at the pose already (a kept start solution) comes back as it is, not one step further.
    again = solve_start_configuration(ik_model, placement.start, placement.rotation, q)
    assert np.array_equal(again, q) and again is not q


def test_unreachable_target_is_refused(
    ik_model: mujoco.MjModel, line: tuple[np.ndarray, np.ndarray]
) -> None:
    far = np.array([0.0, 1.0, 0.25])
    with pytest.raises(InputError, match="out of the UR3e's reach"):
        solve_start_configuration(ik_model, far, np.eye(3))
    # The target jumps 1 m in front of the base at sample 400: refused, with the time.
    positions, rotations = line
    positions = positions.copy()
    positions[400:] = far
    with pytest.raises(InputError, match=r"target at t = 0\.800 s, .* out of the UR3e's reach"):
        track_tool_trajectory(ik_model, positions, rotations, DT, HOME)
    with pytest.raises(InputError, match="leaves the UR3e's reach"):
        check_reachable(TaskPlacement.from_options(distance=1.0))


def test_too_fast_line_is_refused(ik_model: mujoco.MjModel, trajectory: JointTrajectory) -> None:
    # Reference: the same joint path as the feasible 1.6 s line, 8 times faster. The first joint whose
    # speed passes its limit, and when, follow from the 1.6 s trajectory's speeds times 8.
    ratio = 8.0 * np.abs(trajectory.qd) / MAX_JOINT_SPEED
    first_sample = np.argmax(ratio > 1.0, axis=0)
    first_sample[ratio.max(axis=0) <= 1.0] = len(ratio)
    joint = int(np.argmin(first_sample))
    expected_time = first_sample[joint] * DT / 8.0
    positions, rotations = quintic_line(default_placement(), 0.2)
    with pytest.raises(
        InputError, match=rf"speed limit of {JOINT_NAMES[joint]} .* at t = "
    ) as error:
        track_tool_trajectory(ik_model, positions, rotations, DT, HOME)
    reported_time = float(str(error.value).split("t = ")[1].split(" s")[0])
    assert abs(reported_time - expected_time) <= 2.5 * DT


def test_bad_inputs_are_refused(ik_model: mujoco.MjModel) -> None:
    with pytest.raises(InputError, match="tool_rotation"):
        build_ik_model([0.0, 0.0, 0.12], np.diag([1.0, 1.0, -1.0]))
    with pytest.raises(InputError, match="elbow_joint"):
        solve_start_configuration(ik_model, [0.0, 0.3, 0.25], np.eye(3), [0, 0, 4.0, 0, 0, 0])
    with pytest.raises(InputError, match="direction"):
        TaskPlacement.from_options(direction=(0.0, 0.0, 1.0))


def test_servos_follow_the_ik_with_an_unknown_payload(trajectory: JointTrajectory) -> None:
    """MuJoCo physics, position servos with velocity feed-forward, 0.3 kg the controller does not know.

    Reference: the flange pose of the IK joints by DH. Measured: 0.19 mm at most (0.13 mm of it the
    static sag under the payload, tau/kp); the bound 0.5 mm leaves room for step-size changes but fails
    if the gains or the feed-forward are lost (without feed-forward the lag is several mm).
    """
    spec = mujoco.MjSpec.from_file(str(UR3E.mjcf_path))
    spec.body("wrist_3_link").add_body(name="payload", mass=0.3, inertia=[1e-4, 1e-4, 1e-4])
    model = spec.compile()
    data = mujoco.MjData(model)
    kp, kv = servo_gains(model, np.arange(model.nu))
    site = model.site(ATTACHMENT_SITE).id
    hold = 0.3  # s at rest before and after the move
    times = np.arange(0.0, trajectory.t[-1] + hold, model.opt.timestep)
    q_ref = np.column_stack([np.interp(times, trajectory.t, trajectory.q[:, j]) for j in range(6)])
    qd_ref = np.column_stack(
        [np.interp(times, trajectory.t, trajectory.qd[:, j]) for j in range(6)]
    )
    data.qpos[:] = data.ctrl[:] = trajectory.q[0]
    for _ in range(round(hold / model.opt.timestep)):
        mujoco.mj_step(model, data)
    errors = np.empty(len(times))
    torques = np.empty((len(times), 6))
    for i in range(len(times)):
        data.ctrl[:] = feedforward_ctrl(kp, kv, q_ref[i], qd_ref[i])
        mujoco.mj_step(model, data)
        errors[i] = np.linalg.norm(data.site_xpos[site] - forward_kinematics(q_ref[i])[:3, 3])
        torques[i] = data.qfrc_actuator
    assert errors.max() < 5e-4
    # Static sag: the payload's weight over the servo stiffness, well below a millimetre.
    assert 5e-5 < errors[0] < 3e-4
    limits = model.actuator_forcerange[:, 1]
    peak = np.abs(torques).max(axis=0)
    assert np.all(peak < limits), dict(zip(JOINT_NAMES, peak, strict=True))


def test_vectorised_kinematics_matches_mujoco_and_the_dh_table() -> None:
    """The numpy forward kinematics of all rows at once against mj_kinematics row by row on every
    bundled arm, and on the UR3e against its published DH table (an independent reference)."""
    rng = np.random.default_rng(7)
    for name in bundled_robots():
        model = build_ik_model(DEFAULT_TOOL_POSITION, DEFAULT_TOOL_ROTATION, load_robot(name))
        low, high = (
            np.maximum(model.jnt_range[:, 0], -np.pi),
            np.minimum(model.jnt_range[:, 1], np.pi),
        )
        q = rng.uniform(low, high, (40, model.nq))
        positions, rotations = tool_poses(model, q)
        data, site = mujoco.MjData(model), model.site("tool_site").id
        for k, row in enumerate(q):
            data.qpos[:] = row
            mujoco.mj_kinematics(model, data)
            np.testing.assert_allclose(positions[k], data.site_xpos[site], atol=1e-14)
            np.testing.assert_allclose(rotations[k].ravel(), data.site_xmat[site], atol=1e-14)
        if name == "ur3e":
            reference = np.array([forward_kinematics(row) @ TOOL for row in q])
            np.testing.assert_allclose(positions, reference[:, :3, 3], atol=1e-12)
            np.testing.assert_allclose(rotations, reference[:, :3, :3], atol=1e-12)


def test_servo_reference_between_samples_is_second_order(
    ik_model: mujoco.MjModel, trajectory: JointTrajectory, line: tuple[np.ndarray, np.ndarray]
) -> None:
    """The episode's check at every physics step (4 per control sample): the servo reference, linear
    in the joints, against the target, linear in the pose, differ by O(h²): doubling the control
    period quadruples the error; at 2 ms it stays far below the episode's tracking error (~3e-5 m)."""
    positions, rotations = line

    def errors(every: int) -> tuple[float, float]:
        t = DT * np.arange(positions.shape[0])[::every]
        fine = np.linspace(0.0, t[-1], 4 * (t.size - 1) + 1)
        return reference_errors(
            ik_model,
            resample(t, trajectory.q[::every], fine),
            resample(t, positions[::every], fine),
            resample_rotations(t, rotations[::every], fine),
        )

    (position, orientation), (position_2h, orientation_2h) = errors(1), errors(2)
    assert 1e-8 < position < 2e-6
    assert 3.5 < position_2h / position < 4.5
    # The line keeps the tool's orientation: both chords keep it, up to the IK's own ~2e-10 rad.
    assert max(orientation, orientation_2h) < 1e-9
