"""Benchmark of the robot part: IK time per sample (mink at every sample, and mink at the spline's
knots with the spline checked at every sample) and real-time factor of the servo physics.

Run: python tests/benchmarks/bench_ik.py   (not collected by pytest)
Default task: 0.45 m sideways in 1.6 s (quintic, 500 Hz), container 0.12 m below a downward flange;
physics at 1 kHz with position servos (velocity feed-forward) and 0.3 kg at the flange.
"""

from __future__ import annotations

import time

import mujoco
import numpy as np

from sloshtray.sim.robot.description import load_robot
from sloshtray.sim.robot.ik_model import build_ik_model
from sloshtray.sim.robot.ik_tracker import track_tool_trajectory
from sloshtray.sim.robot.servo import feedforward_ctrl, servo_gains
from sloshtray.sim.robot.spline_ik import track_with_spline
from sloshtray.sim.robot.workspace import (
    DEFAULT_TOOL_POSITION,
    DEFAULT_TOOL_ROTATION,
    default_placement,
)

ROBOT = load_robot()
RATE_HZ = 500.0
DURATION = 1.6
REPEATS = 5


def main() -> None:
    placement = default_placement()
    s = np.linspace(0.0, 1.0, round(DURATION * RATE_HZ) + 1)
    positions, rotations = placement.poses(
        placement.distance * (10 * s**3 - 15 * s**4 + 6 * s**5), 0 * s
    )
    ik_model = build_ik_model(DEFAULT_TOOL_POSITION, DEFAULT_TOOL_ROTATION)
    ik_times = []
    for _ in range(REPEATS):
        start = time.perf_counter()
        trajectory = track_tool_trajectory(
            ik_model, positions, rotations, 1.0 / RATE_HZ, ROBOT.home
        )
        ik_times.append(time.perf_counter() - start)
    per_sample = min(ik_times) / len(s)
    print(
        f"IK: {len(s)} samples, best of {REPEATS}: {min(ik_times):.3f} s, {per_sample * 1e3:.3f} ms/sample"
    )
    print(
        f"IK errors: position {trajectory.max_position_error:.2e} m, orientation {trajectory.max_orientation_error:.2e} rad"
    )
    spline_times = []
    for _ in range(REPEATS):
        start = time.perf_counter()
        spline = track_with_spline(ik_model, positions, rotations, 1.0 / RATE_HZ, ROBOT.home)
        spline_times.append(time.perf_counter() - start)
    print(
        f"spline IK: best of {REPEATS}: {min(spline_times) * 1e3:.1f} ms "
        f"(x{min(ik_times) / min(spline_times):.0f} faster), errors position "
        f"{spline.max_position_error:.2e} m, orientation {spline.max_orientation_error:.2e} rad, "
        f"joints within {np.abs(spline.q - trajectory.q).max():.1e} rad of mink at every sample"
    )
    for name, ratio in zip(ROBOT.joints, trajectory.peak_speed_ratio, strict=True):
        print(f"  peak speed / limit {name:20s} {ratio:.3f}")

    spec = mujoco.MjSpec.from_file(str(ROBOT.mjcf_path))
    spec.body("wrist_3_link").add_body(name="payload", mass=0.3, inertia=[1e-4, 1e-4, 1e-4])
    model = spec.compile()
    data = mujoco.MjData(model)
    kp, kv = servo_gains(model, np.arange(model.nu))
    times = np.arange(0.0, trajectory.t[-1], model.opt.timestep)
    ctrl = feedforward_ctrl(
        kp,
        kv,
        np.column_stack([np.interp(times, trajectory.t, trajectory.q[:, j]) for j in range(6)]),
        np.column_stack([np.interp(times, trajectory.t, trajectory.qd[:, j]) for j in range(6)]),
    )
    site = model.site(ROBOT.flange_site).id
    best = np.inf
    for _ in range(REPEATS):
        mujoco.mj_resetData(model, data)
        data.qpos[:] = data.ctrl[:] = trajectory.q[0]
        start = time.perf_counter()
        for row in ctrl:
            data.ctrl[:] = row
            mujoco.mj_step(model, data)
        best = min(best, time.perf_counter() - start)
    print(
        f"servo physics: {len(times)} steps of {model.opt.timestep * 1e3:.1f} ms, "
        f"{best * 1e6 / len(times):.1f} us/step, real-time factor {times[-1] / best:.0f}x "
        f"(final flange position {data.site_xpos[site].round(4)})"
    )


if __name__ == "__main__":
    main()
