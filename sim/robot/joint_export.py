"""The episode's joint trajectory as a file a real controller can play: CSV, ROS 2 JSON, URScript.

The trajectory is in the robot's base frame (the MuJoCo world), one row per plan sample: time [s],
then per driven joint the position [rad], velocity [rad/s] and acceleration [rad/s²]. It starts with
a move from the robot's home configuration to the start pose (a quintic rest-to-rest joint move at
most :data:`APPROACH_SPEED_FRACTION` of each joint's speed limit; it is not slosh-free: run it
without the glass, or fill the glass at the start pose), then the planned move and its hold. It
starts and ends at rest.

Before anything is written, :func:`check_playable` refuses a trajectory whose joint speeds exceed
:data:`SPEED_MARGIN` of the arm's limits, or whose positions leave the joint ranges. No arm publishes
acceleration limits (UR: "not publicly available"), so the peak accelerations are reported, not bounded.

URScript (UR controllers): ``servoj(q, a, v, t, lookahead_time, gain)`` per sample, with t the
sample period (the e-Series controller's period is 2 ms, the default t = 0.002), lookahead_time in
[0.03, 0.2] s and gain in [100, 2000] (UR Script Manual, servoj; a and v are "not used in current
version"); a ``movej`` to the first sample precedes the stream.
"""

from __future__ import annotations

import csv
import io
import json
import math
import os
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from sloshtray import __version__
from sloshtray.errors import InputError
from sloshtray.files import atomic_output, csv_header, read_csv_text, write_json
from sloshtray.sim.robot.description import RobotDescription

SCHEMA = "sloshtray.joint_trajectory/1"
SPEED_MARGIN = 0.95  # the file's joint speeds stay within 95 % of the arm's speed limits
APPROACH_SPEED_FRACTION = 0.5  # the home → start move at most half of each speed limit
APPROACH_MIN_SECONDS = 1.0
UR_CONTROLLER_PERIOD = 0.002  # [s] e-Series servoj default t
SERVOJ_LOOKAHEAD = 0.1  # [s] servoj default, range [0.03, 0.2]
SERVOJ_GAIN = 300.0  # servoj default, range [100, 2000]
FORMATS = (".csv", ".json", ".script")


@dataclass(frozen=True, eq=False)
class JointExport:
    """A joint trajectory to play: times (T,), positions, velocities, accelerations (T, n)."""

    robot_name: str
    joints: tuple[str, ...]
    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    approach_seconds: float  # the home → start move ends here (run it without the glass)
    metadata: dict[str, Any] = field(default_factory=dict)

    @property
    def sample_period(self) -> float:
        return float(self.t[1] - self.t[0])


def quintic_approach(
    home: np.ndarray, start: np.ndarray, max_speed: np.ndarray, period: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Rest-to-rest joint move home → start, s(τ) = 10τ³ − 15τ⁴ + 6τ⁵, sampled every ``period``.

    The duration makes the peak speed (15/8 |Δq| / T) at most APPROACH_SPEED_FRACTION of each limit,
    rounded up to whole samples. Returns q, qd, qdd (K + 1, n), the last row the start at rest.
    """
    delta = np.asarray(start, float) - np.asarray(home, float)
    needed = float(np.max(1.875 * np.abs(delta) / (APPROACH_SPEED_FRACTION * max_speed)))
    samples = math.ceil(max(needed, APPROACH_MIN_SECONDS) / period)
    duration = samples * period
    tau = np.arange(samples + 1) / samples
    s = tau**3 * (10 - 15 * tau + 6 * tau**2)
    ds = 30 * tau**2 * (1 - tau) ** 2 / duration
    dds = 60 * tau * (1 - 3 * tau + 2 * tau**2) / duration**2
    return home + s[:, None] * delta, ds[:, None] * delta, dds[:, None] * delta


def build_export(
    robot: RobotDescription,
    t: np.ndarray,
    q: np.ndarray,
    qd: np.ndarray,
    metadata: dict[str, Any],
) -> JointExport:
    """The approach from home, then the episode's joint samples (t from 0, one period apart)."""
    period = float(t[1] - t[0])
    approach_q, approach_qd, approach_qdd = quintic_approach(
        robot.home, q[0], robot.max_speed, period
    )
    move_qdd = np.gradient(qd, period, axis=0)
    all_q = np.vstack([approach_q[:-1], q])
    all_qd = np.vstack([approach_qd[:-1], qd])
    all_qdd = np.vstack([approach_qdd[:-1], move_qdd])
    count = all_q.shape[0]
    approach_seconds = (approach_q.shape[0] - 1) * period
    return JointExport(
        robot_name=robot.name,
        joints=robot.joints,
        t=period * np.arange(count),
        q=all_q,
        qd=all_qd,
        qdd=all_qdd,
        approach_seconds=approach_seconds,
        metadata=metadata,
    )


def check_playable(export: JointExport, robot: RobotDescription) -> dict[str, float]:
    """InputError (naming joint, value and time) unless speeds ≤ SPEED_MARGIN × limit and every
    position lies in its range; returns the peak speed ratio and the peak acceleration [rad/s²]."""
    ratio = np.abs(export.qd) / robot.max_speed
    k, j = np.unravel_index(int(np.argmax(ratio)), ratio.shape)
    if ratio[k, j] > SPEED_MARGIN:
        raise InputError(
            f"The exported trajectory needs {export.joints[j]} at {abs(export.qd[k, j]):.3f} rad/s at "
            f"t = {export.t[k]:.3f} s, {ratio[k, j]:.3f} of the {robot.label}'s speed limit, beyond "
            f"the export margin of {SPEED_MARGIN:g}; plan a slower move."
        )
    return {
        "peak_speed_ratio": float(ratio[k, j]),
        "peak_acceleration_rad_s2": float(np.abs(export.qdd).max()),
        "speed_margin": SPEED_MARGIN,
    }


def check_export_path(path: str | os.PathLike[str], robot: RobotDescription) -> None:
    """InputError for an unknown file type, or URScript for an arm without a UR controller."""
    suffix = os.path.splitext(os.fspath(path))[1].lower()
    if suffix not in FORMATS:
        raise InputError(
            f"The export file {os.fspath(path)!r} must end in {', '.join(FORMATS)} (CSV, ROS 2 "
            "JointTrajectory JSON, URScript)."
        )
    if suffix == ".script" and robot.controller != "ur":
        raise InputError(
            f"URScript (.script) plays on Universal Robots controllers only; the {robot.label} has "
            "none: export .csv or .json."
        )


def _header(export: JointExport, limits: dict[str, float]) -> dict[str, Any]:
    return {
        "robot": export.robot_name,
        "frame": "robot base (MuJoCo world)",
        "joints": list(export.joints),
        "sample_period_s": export.sample_period,
        "approach_end_s": export.approach_seconds,
        "approach_note": "the move from home to the start pose is not slosh-free: run it without the "
        "glass",
        **limits,
        **export.metadata,
    }


def csv_text(export: JointExport, limits: dict[str, float]) -> str:
    """CSV: '# key: value' header lines (JSON values), then t_s and q/qd/qdd per joint."""
    columns = ["t_s"]
    for kind, unit in (("q", "rad"), ("qd", "rad_s"), ("qdd", "rad_s2")):
        columns += [f"{kind}_{name}_{unit}" for name in export.joints]
    buffer = io.StringIO()
    buffer.write(csv_header(SCHEMA, _header(export, limits), columns))
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(columns)
    for row in np.column_stack([export.t, export.q, export.qd, export.qdd]):
        writer.writerow([repr(float(v)) for v in row])
    return buffer.getvalue()


def json_document(export: JointExport, limits: dict[str, float]) -> dict[str, Any]:
    """A trajectory_msgs/JointTrajectory-shaped document under 'joint_trajectory', with the header."""
    points = []
    for t, q, qd, qdd in zip(export.t, export.q, export.qd, export.qdd, strict=True):
        nanoseconds = round(float(t) * 1e9)
        points.append(
            {
                "positions": q.tolist(),
                "velocities": qd.tolist(),
                "accelerations": qdd.tolist(),
                "effort": [],
                "time_from_start": {"sec": nanoseconds // 10**9, "nanosec": nanoseconds % 10**9},
            }
        )
    return {
        **_header(export, limits),
        "joint_trajectory": {
            "header": {"stamp": {"sec": 0, "nanosec": 0}, "frame_id": "base"},
            "joint_names": list(export.joints),
            "points": points,
        },
    }


def urscript_text(export: JointExport) -> str:
    """A URScript program: movej to the first sample, then servoj at every sample period."""
    period = export.sample_period
    if abs(period - UR_CONTROLLER_PERIOD) > 1e-9:
        raise InputError(
            f"URScript export streams servoj at the controller's {UR_CONTROLLER_PERIOD * 1e3:g} ms "
            f"period; the plan is sampled every {period * 1e3:.4g} ms: plan at --sample-rate 500."
        )
    lines = [
        f"# sloshtray {__version__}: {export.robot_name}, {len(export.t)} samples every "
        f"{period:g} s; servoj(q, a, v, t, lookahead_time, gain) per UR's script manual.",
        f"# The first {export.approach_seconds:.3f} s move from home to the start pose: run them "
        "without the glass.",
        "def sloshtray_trajectory():",
        f"  movej({_ur_list(export.q[0])}, a=1.0, v=0.5)",
    ]
    lines += [
        f"  servoj({_ur_list(q)}, 0, 0, {period:g}, {SERVOJ_LOOKAHEAD:g}, {SERVOJ_GAIN:g})"
        for q in export.q
    ]
    lines += ["  stopj(2.0)", "end", "sloshtray_trajectory()", ""]
    return "\n".join(lines)


def _ur_list(q: np.ndarray) -> str:
    return "[" + ", ".join(f"{float(v):.9f}" for v in q) + "]"


def write_export(
    path: str | os.PathLike[str], export: JointExport, robot: RobotDescription
) -> dict:
    """Check, then write the file atomically by its suffix; returns the limit figures."""
    check_export_path(path, robot)
    limits = check_playable(export, robot)
    suffix = os.path.splitext(os.fspath(path))[1].lower()
    if suffix == ".json":
        write_json(path, json_document(export, limits), schema=SCHEMA)
        return limits
    text = csv_text(export, limits) if suffix == ".csv" else urscript_text(export)
    with atomic_output(path) as handle:
        handle.write(text)
    return limits


def episode_samples(export: JointExport) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The planned move's samples of an export (after the approach from home): t from 0, q, qd."""
    first = round(export.approach_seconds / export.sample_period)
    return export.t[first:] - export.t[first], export.q[first:], export.qd[first:]


def read_export(path: str | os.PathLike[str]) -> JointExport:
    """A CSV or JSON written by :func:`write_export`, read back."""
    suffix = os.path.splitext(os.fspath(path))[1].lower()
    with open(path, encoding="utf-8") as handle:
        text = handle.read()
    if suffix == ".json":
        document = json.loads(text)
        points = document["joint_trajectory"]["points"]
        t = np.array(
            [p["time_from_start"]["sec"] + 1e-9 * p["time_from_start"]["nanosec"] for p in points]
        )
        q = np.array([p["positions"] for p in points])
        qd = np.array([p["velocities"] for p in points])
        qdd = np.array([p["accelerations"] for p in points])
        header = document
    else:
        header, table, _ = read_csv_text(text)
        rows = np.array([[float(v) for v in row] for row in csv.reader(table.splitlines()[1:])])
        n = len(header["joints"])
        t, q, qd, qdd = (
            rows[:, 0],
            rows[:, 1 : 1 + n],
            rows[:, 1 + n : 1 + 2 * n],
            rows[:, 1 + 2 * n :],
        )
    return JointExport(
        robot_name=header["robot"],
        joints=tuple(header["joints"]),
        t=t,
        q=q,
        qd=qd,
        qdd=qdd,
        approach_seconds=float(header["approach_end_s"]),
        metadata={k: header[k] for k in ("model", "plan") if k in header},
    )
