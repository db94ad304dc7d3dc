"""The virtual tray under a time-varying axial specific force: the flat design corrected so its modes rest.

In the tilted container frame every restoring term of the tray system (20)-(21) is gravitational (the
tray's m_T g L̄_T φ, the frozen mass, the pendulums' m_i g l_i of (8c), and the g φ in the lateral
specific force f = ẍ_O − g φ), so the axial specific force f_z' = g σ(t), σ = ((g + z̈) cos φ + a_h
sin φ)/g (a climb, the tray's lift L_P(1 − cos φ), the tilt in a bend), scales the stiffness and
nothing else:

    M q̈ + σ(t) K q = −M e_0 ẍ_P      (the rows θ = [φ, φ_1..φ_N'] of (21); K_θx = 0).

M and K keep their shapes, so M_θθ⁻¹ K_θθ = V Λ V⁻¹ keeps its modes, and η = V⁻¹ θ obeys

    η̈_j + σ(t) λ_j η_j = β_j ẍ_P,      β = −V⁻¹ M_θθ⁻¹ M_θx.

The tuned tray makes β_1 = 0 ((22)-(23)): η_1 stays at rest from rest under ANY σ(t), so mode 1 stays
uncontrollable; the other N' modes (the tray's own and the pendulums' 2..N') need care. The flat
output's states x_f = X z (27) solve the system at σ = 1. Under σ(t), with a pivot correction Δx_P,
the states are x_f + x_e, and the modal remainder η_e = V⁻¹ θ_e obeys, from rest,

    η̈_e,j + σ λ_j η_e,j = −(σ − 1) λ_j η_f,j + β_j Δẍ_P      (the N' controllable modes),

whose first term, left alone, keeps them swinging after the move (mode 2 of the L path). For a
given σ(t) it is linear in Δx_P = Σ_k c_k ψ_k, ψ = B(τ) cos ω_j t and B(τ) sin ω_j t for each
controllable mode (ω_j = √λ_j), B = τ⁴(1 − τ)⁴, τ = t/T: derivatives 0..3 vanish at both ends (the
end points and the rest-to-rest conditions of the move are kept), and each pair reaches its mode at
resonance, so the correction stays small. The 2N' weights solve η_e,j(T) = η̇_e,j(T) = 0. The
container moves as the corrected states: pivot x_P + Δx_P, pitch φ_f + Σ_j V_φj η_e,j, lateral
specific force ẍ_P − L_P φ̈ − σ g φ (what the liquid's (8c) feels under σ). Also the end velocity
that the pose's z̈ tan φ term leaves (spatial_plan) is taken out through the pivot, along ṡ(t), so
that the pose realises the design's lateral force exactly. σ(t) is the pose's own f_z', so pose, σ,
weights and the goal shift are iterated to a fixed point (:func:`.spatial_plan.plan_task`; a Newton
step on the weights per iteration, its Jacobian the basis's final modal states).
"""

from __future__ import annotations

from dataclasses import dataclass
from math import comb

import numpy as np

from sloshtray.control.flat_output import FlatOutput
from sloshtray.control.large_pitch import hermite_integral
from sloshtray.control.maneuvers import Design, Motion, flat_motion
from sloshtray.control.rest_to_rest import bump_derivative
from sloshtray.control.task.vertical_check import varying_stiffness_response
from sloshtray.control.tray_system import SymmetricPencil


def specific_force(
    origin: np.ndarray, rotation: np.ndarray, g: float
) -> tuple[np.ndarray, np.ndarray]:
    """f' = Rᵀ(a_O + g e_z) (T, 3) in the tilted frame and its rate, from the pose's jets: the origin
    (≥ 4, T, 3) and the tilt rotation (≥ 2, T, 3, 3)."""
    world = origin[2].copy()
    world[:, 2] += g
    force = np.einsum("tji,tj->ti", rotation[0], world)
    rate = np.einsum("tji,tj->ti", rotation[1], world)
    return force, rate + np.einsum("tji,tj->ti", rotation[0], origin[3])


@dataclass(frozen=True)
class TrayModes:
    """The controllable modes of a tray system: λ_j [1/s²] (m,), rows of V⁻¹ onto θ (m, N' + 1),
    the input's share β_j (m,) of η̈_j = −λ_j η_j + β_j ẍ_P and the pitch's share V_φj (m,)."""

    eigenvalues: np.ndarray
    projection: np.ndarray
    inputs: np.ndarray
    pitch_shapes: np.ndarray


def tray_modes(plan_design: Design) -> TrayModes:
    """The modes of M_θθ⁻¹ K_θθ that the input reaches (all but the tray's uncontrollable one), by
    the symmetric pencil K_θθ φ = λ M_θθ φ as the tray tuning solves it; each V_j of unit length."""
    system = plan_design.system
    assert system is not None and plan_design.flat is not None
    M, K = system.mass, system.stiffness
    pencil = SymmetricPencil.solve(M[1:, 1:], K[1:, 1:])
    lengths = np.linalg.norm(pencil.shapes, axis=0)
    vectors = pencil.shapes / lengths  # V (N' + 1, N' + 1): V⁻¹ = diag(lengths) φᵀ M_θθ
    projection = lengths[:, None] * pencil.momenta.T
    inputs = lengths * pencil.forcing(M[1:, 0])  # β = −V⁻¹ M_θθ⁻¹ M_θx
    reach = np.abs(inputs) / np.linalg.norm(projection, axis=1)
    uncontrollable = (system.A.shape[0] - plan_design.flat.order) // 2
    keep = np.sort(np.argsort(reach)[uncontrollable:])
    return TrayModes(pencil.squared[keep], projection[keep], inputs[keep], vectors[0, keep])


def correction_basis(t: np.ndarray, duration: float, frequencies: np.ndarray) -> np.ndarray:
    """ψ and its time derivatives 0..3, (2m, 4, T): B(τ) cos ω_j t and B(τ) sin ω_j t for each
    frequency ω_j [rad/s], B = τ^4 (1 − τ)^4 (τ = t/T) over the move and zero outside it, so every
    derivative 0..3 vanishes at both ends."""
    tau = np.clip(t / duration, 0.0, 1.0)
    bump = np.array([bump_derivative(tau, 4, j) / duration**j for j in range(4)])
    basis = []
    for omega in frequencies:
        for phase in (0.0, -np.pi / 2):  # cos ω t, sin ω t
            wave = np.array(
                [omega**n * np.cos(omega * t + phase + n * np.pi / 2) for n in range(4)]
            )
            basis.append(
                [sum(comb(n, j) * bump[j] * wave[n - j] for j in range(n + 1)) for n in range(4)]
            )
    return np.array(basis)


class VaryingGravityDesign:
    """The flat design of one tray with its pivot corrected for σ(t), on one time grid (t, end of
    the move), for ``axes`` flat outputs. Each call of :meth:`motions` takes one Newton step on the
    correction's weights, its Jacobian the basis's final modal states under a recent σ (renewed
    when σ has moved by more than ``JACOBIAN_RENEWAL``), so that, iterated with σ to the fixed
    point, the modes end at rest. The step's remainder is updated by linearity (the basis's
    responses), exact at the fixed point, where the step vanishes."""

    JACOBIAN_RENEWAL = 1e-3

    def __init__(
        self, plan_design: Design, t: np.ndarray, end: int, time_law: np.ndarray, axes: int = 2
    ) -> None:
        assert plan_design.flat is not None
        self.flat: FlatOutput = plan_design.flat
        self.modes = tray_modes(plan_design)
        self.t, self.end = t, end
        # The pivot's share in taking out a container velocity along ṡ: ∫s, s, ṡ, s̈ (4, T).
        self.stop_shape = np.vstack([hermite_integral(t, time_law[0], time_law[1]), time_law[:3]])
        self.basis = correction_basis(t, t[end], np.sqrt(self.modes.eigenvalues))
        self.weights = np.zeros((axes, len(self.basis)))
        self.jacobian_scale: np.ndarray | None = None
        self.jacobian = np.eye(len(self.basis))
        self.responses = np.zeros((len(self.basis), self.modes.eigenvalues.size, end + 1, 2))
        self.previous: list[np.ndarray | None] = [None] * axes  # warm starts of the remainders

    def _renew_jacobian(self, scale: np.ndarray, scale_rate: np.ndarray) -> None:
        """The final modal states (2m, 2m) of the basis under σ (if σ moved since the last)."""
        if self.jacobian_scale is not None:
            if np.abs(scale - self.jacobian_scale).max() <= self.JACOBIAN_RENEWAL:
                return
        beta = self.modes.inputs[:, None]
        self.responses = np.array(
            [self._modal(beta * psi[2], beta * psi[3], scale, scale_rate) for psi in self.basis]
        )
        self.jacobian = self.responses[:, :, self.end].reshape(len(self.basis), -1).T
        self.jacobian_scale = scale.copy()

    def _modal(
        self,
        drive: np.ndarray,
        drive_rate: np.ndarray,
        scale: np.ndarray,
        scale_rate: np.ndarray,
        guess: np.ndarray | None = None,
    ) -> np.ndarray:
        """States (m, end + 1, 2) over the move of η̈_j + σ λ_j η_j = drive_j from rest, drive and
        its rate (m, T); ``guess`` (m, end + 1, 2) starts the iteration."""
        move = slice(0, self.end + 1)
        guesses = [None] * len(drive) if guess is None else list(guess)
        return np.array(
            [
                varying_stiffness_response(
                    self.t[move], self.end, float(np.sqrt(lam)), scale, scale_rate, d, r, start
                )
                for lam, d, r, start in zip(
                    self.modes.eigenvalues, drive, drive_rate, guesses, strict=True
                )
            ]
        )

    def _remainder(
        self,
        flat: np.ndarray,
        flat_rate: np.ndarray,
        pivot: np.ndarray,
        scale: np.ndarray,
        scale_rate: np.ndarray,
        guess: np.ndarray | None,
    ) -> np.ndarray:
        """η_e (m, end + 1, 2) from rest: forced by −(σ − 1) λ η_f (η_f and its rate (m, T)) and
        by the pivot's correction (4, T) through β."""
        beta, lam = self.modes.inputs[:, None], self.modes.eigenvalues[:, None]
        drive = -(scale - 1) * lam * flat + beta * pivot[2]
        rate = -lam * (scale_rate * flat + (scale - 1) * flat_rate) + beta * pivot[3]
        return self._modal(drive, rate, scale, scale_rate, guess)

    def motions(
        self,
        flat_outputs: list[np.ndarray],
        scale: np.ndarray,
        scale_rate: np.ndarray,
        taken_out: np.ndarray,
    ) -> tuple[list[Motion], float]:
        """Pivot and pitch of each axis's flat output (≥ n_c + 2, T) under σ = ``scale`` (T,) and
        its rate: the flat design plus Σ c_k ψ_k on the pivot, and minus ``taken_out`` (axes,) [m/s]
        along ṡ (the container's end velocity of the pose, so that the pose need not remove it
        outside the design); and the largest final modal state [η_e, η̇_e/ω] of these motions
        relative to the modes' excursion (0 when at rest)."""
        scale = np.broadcast_to(scale, self.t.shape)
        scale_rate = np.broadcast_to(scale_rate, self.t.shape)
        if np.all(scale == 1) and not np.any(taken_out) and not np.any(self.weights):
            return [flat_motion(self.flat, y) for y in flat_outputs], 0.0  # the constant-g design
        self._renew_jacobian(scale, scale_rate)
        beta, lam = self.modes.inputs[:, None], self.modes.eigenvalues[:, None]
        half = self.flat.coefficients.size // 2
        move = slice(0, self.end + 1)
        s, s_rate = scale[move], scale_rate[move]
        motions, miss = [], 0.0
        for axis, y in enumerate(flat_outputs):
            states = self.flat.states(y[: self.flat.order].T)
            f = (states[:, 1:half] @ self.modes.projection.T).T  # η_f (m, T)
            f_rate = (states[:, half + 1 :] @ self.modes.projection.T).T
            stop = -taken_out[axis] * self.stop_shape
            pivot = stop + np.tensordot(self.weights[axis], self.basis, axes=1)  # (4, T)
            remainder = self._remainder(f, f_rate, pivot, scale, scale_rate, self.previous[axis])
            self.previous[axis] = remainder
            final = remainder[:, self.end]  # (m, 2)
            excursion = max(float(np.abs(f).max()), 1e-12)  # [rad]
            final_scaled = np.hypot(final[:, 0], final[:, 1] / np.sqrt(self.modes.eigenvalues))
            miss = max(miss, float(final_scaled.max()) / excursion)
            step = -np.linalg.solve(self.jacobian, final.ravel())
            self.weights[axis] += step
            pivot = stop + np.tensordot(self.weights[axis], self.basis, axes=1)
            remainder = remainder + np.tensordot(step, self.responses, axes=1)
            eta, eta_rate = remainder[:, :, 0], remainder[:, :, 1]
            f, f_rate = f[:, move], f_rate[:, move]
            jets = np.stack(
                [
                    eta,
                    eta_rate,
                    -lam * (s * eta + (s - 1) * f) + beta * pivot[2, move],
                    -lam * (s_rate * (eta + f) + s * eta_rate + (s - 1) * f_rate)
                    + beta * pivot[3, move],
                ]
            )  # η_e and its derivatives 1..3 over the move, (4, m, T)
            motion = flat_motion(self.flat, y)
            motion.pivot[:] += pivot
            motion.pitch[:, move] += np.einsum("j,kjt->kt", self.modes.pitch_shapes, jets)
            motions.append(motion)
        return motions, miss
