"""Why the sampled linear model and the planner's linear check of the same L path differ, and by what order.

Run: python tests/benchmarks/bench_tilt_order.py [--scales 1,0.5,0.25] [--rates 500,1000]
(not collected by pytest). The L path (assets/tasks/l-path.toml) with its distances scaled about the
start (same duration, tolerance scaled too), planned by the tray; per scale and plan sample rate it
prints the residual swing of each pendulum [rad] and the residual wall elevation [mm] of:

- ``plan``: the planner's linear check (the design's tilt angles φ_x, φ_y: pitch term φ̈);
- ``Ω̇ exact``: the sampled model's solver on the plan's exact jets: f' from them, the pitch term the
  body angular acceleration of the exact tilt frame, vee(R_tᵀ R̈_t);
- ``sampled``: :func:`~sloshtray.control.task.sampled_motion.sampled_response` on the sampled poses
  (second differences, np.gradient, first-order hold);
- ``ODE φ̈`` / ``ODE Ω̇``: the linear pendulum (8c) with the vertical term by scipy's DOP853 (rtol 1e-12)
  on the plan's jets (cubic Hermite interpolation of values and rates);
- ``nonlinear``: each pendulum as a point mass on a rod from its hinge (depth L_i on the glass axis) in
  the exact pose, the spherical pendulum n̈ = (a − (a·n) n)/l − |ṅ|² n, a = −g e_z − q̈ (DOP853).

Measured (deterministic, so load does not matter), scale 1 / 0.5 / 0.25 at 500 Hz: pendulum 1 plan
1.2e-13 / 1.9e-14 / 1.0e-14 rad, Ω̇ exact 1.20e-4 / 1.70e-5 / 2.19e-6 (cubic: x7.1, x7.8), sampled
1.19e-4 / 1.70e-5 / 2.26e-6, ODE Ω̇ as Ω̇ exact, nonlinear 4.33e-4 / 6.10e-5 / 7.87e-6 (cubic);
pendulum 3 (not in the controller: first order) 3.37e-4 / 2.39e-4 / 1.28e-4 in all; residual
elevation plan 0.00022 / 0.00012 / 0.00006 mm, sampled 0.0063 / 0.00099 / 0.00018 mm, nonlinear
0.0226 / 0.0033 / 0.00047 mm. MuJoCo's episode of the full L (RK4, 1 kHz): 0.0225 mm, residual swing
4.34e-4, 9.82e-4, 4.28e-4 rad, the nonlinear reference's 4.33e-4, 9.70e-4, 4.33e-4. At 1000 Hz the
same to three digits.
"""

from __future__ import annotations

import argparse
import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")

import numpy as np
from scipy.integrate import solve_ivp
from scipy.interpolate import CubicHermiteSpline

from sloshtray.control.slosh_measures import first_mode_period, peak_and_residual
from sloshtray.control.task import sampled_motion
from sloshtray.control.task.spatial_plan import amplitude, plan_task
from sloshtray.control.task.task import task_from_mapping
from sloshtray.control.task.varying_gravity import specific_force
from sloshtray.identification.model_source import load_model

START = np.array([-0.15, 0.20, 0.25])  # assets/tasks/l-path.toml
VIA, GOAL = np.array([0.075, 0.20, 0.25]), np.array([0.075, 0.425, 0.25])
SOLVER = {"method": "DOP853", "rtol": 1e-12, "atol": 1e-16, "max_step": 2e-3}


def vee(skew: np.ndarray) -> np.ndarray:
    """The vector (T, 3) of the skew parts of (T, 3, 3)."""
    return 0.5 * np.stack(
        [
            skew[:, 2, 1] - skew[:, 1, 2],
            skew[:, 0, 2] - skew[:, 2, 0],
            skew[:, 1, 0] - skew[:, 0, 1],
        ],
        axis=-1,
    )


def body_pitch(rotation: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The pitch accelerations (T, 2) of both axes (about y, about −x) of the tilt frame's jet
    (4, T, 3, 3), Ω̇ = vee(RᵀR̈), and their rates vee(ṘᵀR̈ + RᵀR⃛)."""
    spin = vee(np.einsum("tji,tjk->tik", rotation[0], rotation[2]))
    rate = vee(
        np.einsum("tji,tjk->tik", rotation[1], rotation[2])
        + np.einsum("tji,tjk->tik", rotation[0], rotation[3])
    )
    return np.stack([spin[:, 1], -spin[:, 0]], -1), np.stack([rate[:, 1], -rate[:, 0]], -1)


def ode_linear(model, t, force, pitch):
    """Angles and rates (T, N, 2) of (8c) with the vertical term, DOP853, inputs as splines."""
    out = np.zeros((2, t.size, model.n_pendulums, 2))
    for i, p in enumerate(model.pendulums):

        def rhs(s, y, p=p):
            f, q = force(s), pitch(s)
            return [y[1], (f[0] - p.mass_depth * q[0] - f[2] * y[0]) / p.l, y[3],
                    (f[1] - p.mass_depth * q[1] - f[2] * y[2]) / p.l]  # fmt: skip

        y = solve_ivp(rhs, (0, t[-1]), [0.0] * 4, t_eval=t, **SOLVER).y
        out[0, :, i], out[1, :, i] = y[[0, 2]].T, y[[1, 3]].T
    return out[0], out[1]


def ode_nonlinear(model, t, acceleration, axis_acceleration):
    """Angles (T, N, 2) ≈ −n_x, −n_y of point masses on rods from the hinges q = O − L R_t e_z
    (world frame: the tilt frame once the container rests level) and their rates."""
    out = np.zeros((2, t.size, model.n_pendulums, 2))
    for i, p in enumerate(model.pendulums):

        def rhs(s, y, p=p):
            n, rate = y[:3], y[3:]
            a = -model.g * np.array([0.0, 0.0, 1.0]) - (
                acceleration(s) - p.L * axis_acceleration(s)
            )
            return np.concatenate([rate, (a - (a @ n) * n) / p.l - (rate @ rate) * n])

        y = solve_ivp(rhs, (0, t[-1]), [0, 0, -1.0, 0, 0, 0], t_eval=t, **SOLVER).y
        out[0, :, i], out[1, :, i] = -y[:2].T, -y[3:5].T
    return out[0], out[1]


def row(model, t, duration, name, angles, rates, force):
    """Print the residual swing of every pendulum and the residual elevation."""
    period = first_mode_period(model)
    _, swing = peak_and_residual(t, amplitude(model, angles, rates), duration, period)
    _, eta = peak_and_residual(
        t, sampled_motion.wall_elevation(model, angles, force), duration, period
    )
    print(f"  {name:12}" + "".join(f" {v:10.3e}" for v in swing) + f" {eta * 1e3:12.3g}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scales", default="1,0.5,0.25")
    parser.add_argument("--rates", default="500,1000")
    args = parser.parse_args()
    model = load_model("martini")
    for rate in [float(v) for v in args.rates.split(",")]:
        for scale in [float(v) for v in args.scales.split(",")]:
            via, goal = START + scale * (VIA - START), START + scale * (GOAL - START)
            spec = {"start": START.tolist(), "via": [via.tolist()], "goal": goal.tolist()}
            task = task_from_mapping({**spec, "duration": 2.0, "tolerance": 0.02 * scale})
            plan = plan_task(model, task, sample_rate=rate)
            tr = plan.trajectory
            t = tr.t
            force, force_rate = specific_force(tr.origin, tr.tilt_rotation, model.g)
            pitch, pitch_rate = body_pitch(tr.tilt_rotation)
            print(f"scale {scale:g}, {rate:g} Hz, max tilt {plan.summary['max_pitch']:.3f} rad")
            labels = "".join(f" {f'φ_{i + 1} [rad]':>10}" for i in range(model.n_pendulums))
            print(f"  {'':12}{labels} {'Δη [mm]':>12}")
            row(model, t, tr.duration, "plan", tr.angles, tr.angle_rates, force)
            exact = sampled_motion.tilt_frame_response(model, t, force, pitch)
            row(model, t, tr.duration, "Ω̇ exact", *exact, force)
            sampled = sampled_motion.sampled_response(model, t, tr.origin[0], tr.tilt_rotation[0])
            row(model, t, tr.duration, "sampled", *sampled)
            if rate != float(args.rates.split(",")[0]):
                continue  # the references once, at the first rate
            spline = CubicHermiteSpline(t, force, force_rate, axis=0)
            design = CubicHermiteSpline(t, tr.tilt[2], tr.tilt[3], axis=0)
            row(model, t, tr.duration, "ODE φ̈", *ode_linear(model, t, spline, design), force)
            body = CubicHermiteSpline(t, pitch, pitch_rate, axis=0)
            row(model, t, tr.duration, "ODE Ω̇", *ode_linear(model, t, spline, body), force)
            acceleration = CubicHermiteSpline(t, tr.origin[2], tr.origin[3], axis=0)
            axis = CubicHermiteSpline(t, tr.tilt_rotation[2, :, :, 2], tr.tilt_rotation[3, :, :, 2])
            level = np.tile([0.0, 0.0, model.g], (t.size, 1))  # the elevation after the move
            row(
                model,
                t,
                tr.duration,
                "nonlinear",
                *ode_nonlinear(model, t, acceleration, axis),
                level,
            )


if __name__ == "__main__":
    main()
