"""The container motions of each planning method, as pivot and pitch samples with derivatives to jerk.

Every method moves along the same rest-to-rest polynomial family (29) (order 2r + 1, derivatives 1..r
zero at both ends, r = 2N' + 2):
- ``tray``: the flat output of the tuned tray system (21)-(28) follows the polynomial;
- ``tray-robust``: the same tuned tray, its flat output on a time law whose rate spectrum vanishes at
  every pendulum's frequency, doubly at the first (robust_time_law): a frequency error then leaves a
  residual of second order (third for mode 1) instead of first;
- ``tray-untuned``: the same tray, its mass at the liquid's centre of mass, the liquid taken as rigid
  (no pendulum in the controller; SpillNot-style, ref. [36]);
- ``upright``: the container origin follows the polynomial, upright;
- ``zv``, ``zvd``: the upright polynomial convolved with a ZV / ZVD shaper on the first mode, the total
  duration kept;
- ``waiter``: the upright path, the container axis along g − a at every instant.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from sloshtray.control.flat_output import FlatOutput, flat_output
from sloshtray.control.rest_to_rest import shaped_transition, transition
from sloshtray.control.robust_time_law import null_coefficients, nulling_transition
from sloshtray.control.tray_system import (
    TraySystem,
    check_control_modes,
    check_tray,
    tray_system,
)
from sloshtray.control.tray_tuning import TrayTuning, tune_tray_length
from sloshtray.defaults import METHODS
from sloshtray.errors import InputError
from sloshtray.identification.pendulum_model import PendulumModel

# Impulse amplitudes and delays in half periods of the first mode (Singer & Seering's ZV, ZVD).
_SHAPERS = {"zv": ((0.5, 0.5), (0.0, 1.0)), "zvd": ((0.25, 0.5, 0.25), (0.0, 1.0, 2.0))}


@dataclass(frozen=True)
class Design:
    """What a method computes once per model and tray (not per duration): tuning and flat output."""

    method: str
    zero_derivatives: int  # r of the polynomial (29)
    pivot_height: float  # L_P [m] of the container motion (0 without a tray)
    tray_length: float | None
    tuning: TrayTuning | None = None
    flat: FlatOutput | None = None
    spectral_zeros: tuple[float, ...] = ()  # ω [rad/s] where the time law's rate spectrum vanishes
    spectral_double_zeros: tuple[float, ...] = ()  # ... where its derivative in ω vanishes too
    system: TraySystem | None = None  # the tray system (21) of the flat output


@dataclass(frozen=True)
class Motion:
    """Pivot displacement and pitch with derivatives 0..3, each (4, T)."""

    pivot: np.ndarray
    pitch: np.ndarray


def design(
    model: PendulumModel, method: str, tray_mass: float, pivot_height: float, control_modes: int
) -> Design:
    """Tune (``tray``) and decompose (tray methods) once; the polynomial has r = 2N' + 2."""
    if method not in METHODS:
        raise InputError(f"The method is {method!r}; choose one of {', '.join(METHODS)}.")
    check_control_modes(model, control_modes)
    r = 2 * control_modes + 2
    if method in ("tray", "tray-robust"):
        tuning = tune_tray_length(model, pivot_height, tray_mass, control_modes)
        flat = flat_output(tuning.system.A, tuning.system.b, uncontrollable=2)
        tuned = Design(
            method, r, pivot_height, tuning.tray_length, tuning, flat, system=tuning.system
        )
        if method == "tray":
            return tuned
        # Every pendulum's frequency nulled, the tuned (first) one doubly: README, "The robust tray".
        zeros = tuple(float(w) for w in model.natural_frequencies)
        return replace(tuned, spectral_zeros=zeros, spectral_double_zeros=zeros[:1])
    if method == "tray-untuned":
        check_tray(pivot_height, tray_mass)
        length = model.centre_of_mass_depth
        system = tray_system(model, pivot_height, tray_mass, length, control_modes=0)
        flat = flat_output(system.A, system.b, 0)
        return Design(method, r, pivot_height, length, None, flat, system=system)
    return Design(method, r, 0.0, None)


def flat_motion(flat: FlatOutput, y: np.ndarray) -> Motion:
    """x_P, φ and derivatives from flat-output derivatives y (≥ n_c + 2, T) by (27)-(28)."""
    n_c, half = flat.order, flat.coefficients.size // 2
    x = flat.states(y[:n_c].T)  # (T, 2n): q and q̇
    q_dd = flat.states(y[1 : n_c + 1].T)[:, half:]
    q_ddd = flat.states(y[2 : n_c + 2].T)[:, half:]
    pivot = np.vstack([x[:, 0], x[:, half], flat.input(y[: n_c + 1].T), q_ddd[:, 0]])
    pitch = np.vstack([x[:, 1], x[:, half + 1], q_dd[:, 1], q_ddd[:, 1]])
    return Motion(pivot, pitch)


def _waiter_pitch(path: np.ndarray, g: float) -> np.ndarray:
    """φ = atan(p̈/g) and its derivatives 1..3 from the path's derivatives 0..5 (horizontal origin)."""
    a, j, s, c = path[2], path[3], path[4], path[5]
    d = g**2 + a**2
    return np.vstack(
        [
            np.arctan2(a, g),
            g * j / d,
            g * s / d - 2 * g * a * j**2 / d**2,
            g * c / d - 6 * g * a * j * s / d**2 - 2 * g * j**3 / d**2 + 8 * g * a**2 * j**3 / d**3,
        ]
    )


def motion(
    model: PendulumModel, plan_design: Design, t: np.ndarray, distance: float, duration: float
) -> Motion:
    """The method's pivot and pitch samples at t [s] for a move of ``distance`` [m] in ``duration`` [s]."""
    method, r = plan_design.method, plan_design.zero_derivatives
    if plan_design.flat is not None:
        orders = plan_design.flat.order + 2
        if plan_design.spectral_zeros:
            zeros = np.array(plan_design.spectral_zeros) * duration
            doubles = np.array(plan_design.spectral_double_zeros) * duration
            law = nulling_transition(t, duration, r, orders, null_coefficients(r, zeros, doubles))
        else:
            law = transition(t, duration, r, orders)
        y = distance * law
        return flat_motion(plan_design.flat, y)
    if method in _SHAPERS:
        amplitudes, half_periods = _SHAPERS[method]
        delays = np.array(half_periods) * np.pi / model.natural_frequencies[0]
        if delays[-1] >= duration:
            raise InputError(
                f"The duration {duration:g} s is too short for the {method.upper()} shaper, whose "
                f"impulses span {delays[-1]:.4g} s; choose a longer duration."
            )
        path = distance * shaped_transition(t, duration - delays[-1], r, 4, amplitudes, delays)
        return Motion(path, np.zeros_like(path))
    path = distance * transition(t, duration, r, 6 if method == "waiter" else 4)
    if method == "waiter":
        return Motion(path[:4], _waiter_pitch(path, model.g))
    return Motion(path, np.zeros_like(path))
