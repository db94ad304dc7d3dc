"""The linear model under a sampled container motion in 3-D: both axes in the frame that does not yaw.

A container pose R(t), O(t) (rotation container-to-world, origin) splits into R = R_t Rz(ψ): the tilt
R_t, the smallest rotation taking e_z to the glass axis a = R e_z (Rodrigues about e_z × a, as the
planner tilts), and a yaw ψ about the glass axis, which an axisymmetric container's liquid does not
follow. In the tilt frame each horizontal axis is the straight line's linear model (8c), driven by its
component of the specific force f' = R_tᵀ (Ö + g e_z) and by the tilt frame's angular acceleration
Ω̇ = d/dt vee(R_tᵀ Ṙ_t) (about y for the x axis, about −x for the y axis), with the vertical term: the
axial f_z' in place of g in every restoring term (:mod:`.vertical_check`, as the planner's linear
check). Used for an episode's traces (MuJoCo's motion) and for any sampled trajectory (the
AntiSloshing paths with their own timing).

Against the planner's linear check (:mod:`.spatial_plan`) of the same planned poses this model differs
in one term, by third order in the move's amplitude: the planner's check is driven by the design's
tilt angles, φ̈_x and φ̈_y, this model by the pose's Ω̇. The two agree to first order, and exactly on a
straight line; when the tilt direction turns (a bend), the body rate of the Rodrigues tilt R(φ) is φ̇
along φ but (sin|φ|/|φ|) φ̇ across it, so Ω̇ − φ̈ = O(|φ|² φ̈). The tray cancels mode 1 for the design's
φ̈ only. On the L path (tilt up to 0.26 rad, max |Ω̇ − φ̈| 0.033 of 8.4 rad/s²) mode 1's residual is
1.2e-13 rad in the planner's check and 1.2e-4 rad here, the wall elevation 0.00022 against 0.0063 mm;
the same jets with the exact Ω̇ = vee(R_tᵀ R̈_t) give 1.20e-4 rad, 0.0063 mm, as at 1 kHz, so the
differencing does not contribute. Distances scaled by 1/2 and 1/4: mode 1 here 1.7e-5, 2.2e-6 rad
(x7.1, x7.8: cubic), mode 3 (not in the controller, first order) the same in both, 2.4e-4, 1.3e-4
rad. Neither linear measure holds all third-order terms: point-mass pendulums on their hinges in the
exact pose (scipy DOP853) leave 4.33e-4, 9.70e-4, 4.33e-4 rad (mode 1 cubic too) and 0.0226 mm,
MuJoCo's 4.34e-4, 9.82e-4, 4.28e-4 rad and 0.0225 mm (tests/benchmarks/bench_tilt_order.py).
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from sloshtray.control.pendulum_response import each_pendulum, pendulum_drive
from sloshtray.control.task.vertical_check import varying_stiffness_response
from sloshtray.identification.pendulum_model import Pendulum, PendulumModel
from sloshtray.rotations import tilt_rotations_world_container


def second_difference(values: np.ndarray, t: np.ndarray) -> np.ndarray:
    """d²/dt² of uniformly sampled values: (v_{k+1} − 2v_k + v_{k−1})/h², ends copied from neighbours."""
    h = float(t[1] - t[0])
    result = np.empty_like(values)
    result[1:-1] = (values[2:] - 2 * values[1:-1] + values[:-2]) / h**2
    result[0], result[-1] = result[1], result[-2]
    return result


def tilt_frames(rotation: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The tilt R_t (T, 3, 3) and the yaw ψ (T,) [rad] of container frames R = R_t Rz(ψ) (T, 3, 3).

    R_t turns about e_z × a by the angle between e_z and the glass axis a = R e_z.
    """
    tilt = tilt_rotations_world_container(rotation[:, :, 2])
    yawed = np.einsum("tji,tjk->tik", tilt, rotation)
    return tilt, np.arctan2(yawed[:, 1, 0], yawed[:, 0, 0])


def specific_force(t: np.ndarray, positions: np.ndarray, tilt: np.ndarray, g: float) -> np.ndarray:
    """f' (T, 3) [m/s²] in the tilt frames R_t (T, 3, 3) (:func:`tilt_frames`), from sampled
    positions (second differences)."""
    acceleration = second_difference(positions, t)
    acceleration[:, 2] += g
    return np.einsum("tji,tj->ti", tilt, acceleration)


def tilt_angular_acceleration(t: np.ndarray, tilt: np.ndarray) -> np.ndarray:
    """Ω̇ (T, 3) [rad/s²] of the tilt frames R_t (T, 3, 3), in them: the body rate vee(R_tᵀ Ṙ_t),
    differentiated."""
    rate = np.gradient(tilt, t, axis=0)
    skew = np.einsum("tji,tjk->tik", tilt, rate)
    omega = 0.5 * np.column_stack(
        [
            skew[:, 2, 1] - skew[:, 1, 2],
            skew[:, 0, 2] - skew[:, 2, 0],
            skew[:, 1, 0] - skew[:, 0, 1],
        ]
    )
    return np.gradient(omega, t, axis=0)


def sampled_response(
    model: PendulumModel,
    t: npt.ArrayLike,
    positions: npt.ArrayLike,
    rotations: npt.ArrayLike,
    damping_ratios: npt.ArrayLike | None = None,
    initial: np.ndarray | None = None,
    tilt: np.ndarray | None = None,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The pendulums of both axes (angles and rates (T, N, 2), tilt frame) under the sampled motion
    (uniform t (T,), positions (T, 3), rotations (T, 3, 3)), from rest or ``initial`` (N, 2, 2): rows
    [φ, φ̇] per pendulum and axis; and f' (T, 3). ``tilt``: the rotations' tilt frames, when the
    caller has them (:func:`tilt_frames`)."""
    t = np.asarray(t, dtype=float)
    positions = np.asarray(positions, float)
    if tilt is None:
        tilt, _ = tilt_frames(np.asarray(rotations, float))
    force = specific_force(t, positions, tilt, model.g)
    spin = tilt_angular_acceleration(t, tilt)
    pitch_acceleration = np.column_stack([spin[:, 1], -spin[:, 0]])
    angles, rates = tilt_frame_response(
        model, t, force, pitch_acceleration, damping_ratios, initial
    )
    return angles, rates, force


def tilt_frame_response(
    model: PendulumModel,
    t: np.ndarray,
    force: np.ndarray,
    pitch_acceleration: np.ndarray,
    damping_ratios: npt.ArrayLike | None = None,
    initial: np.ndarray | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """Angles and rates (T, N, 2) of (8c) with the vertical term on both axes of the tilt frame:
    f' (T, 3) and the pitch accelerations (T, 2) (Ω̇ about y, about −x), held first-order."""
    n = model.n_pendulums
    zeta = np.zeros(n) if damping_ratios is None else np.asarray(damping_ratios, float).reshape(n)

    def respond(i: int, pendulum: Pendulum, omega: float) -> np.ndarray:
        """[φ, φ̇] (T, 2, 2) of the pendulum on each axis."""
        axes = [
            varying_stiffness_response(
                t,
                t.size - 1,
                omega,
                force[:, 2] / model.g,
                None,
                pendulum_drive(pendulum, force[:, a], pitch_acceleration[:, a]),
                None,
                zeta=float(zeta[i]),
                initial=None if initial is None else initial[i, :, a],
            )
            for a in range(2)
        ]
        return np.stack(axes, axis=1)

    states = each_pendulum(model, respond)  # (T, N, 2, 2): [φ, φ̇] per pendulum and axis
    return states[..., 0], states[..., 1]


def wall_elevation(model: PendulumModel, angles: np.ndarray, force: np.ndarray) -> np.ndarray:
    """max over the wall of |Δη| (T,) [m] of both axes' pendulum angles (T, N, 2) under f' (T, 3),
    tilt frame: the m = 1 field of each axis, hypot of the two (the largest over the perimeter)."""
    assert model.elevation is not None
    per_axis = [model.elevation.evaluate(angles[..., a], force[:, a], model.g) for a in range(2)]
    return np.hypot(*per_axis).max(axis=1)
