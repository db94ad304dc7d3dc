"""The Martini glass, end to end from Python: the README's table "Results on the Martini glass".

    python examples/martini_chain.py               # every column (about a minute)
    python examples/martini_chain.py --plan-only   # the plan columns only (a second)
    python examples/martini_chain.py --simulate tray --no-fe   # MuJoCo for the tray row only

Uses only sloshtray's public names. Residual = max over three first-mode periods after the move,
wall elevation Δη at ±x, in mm.
"""

import argparse

import sloshtray as st

METHODS = ("tray", "upright", "zv", "zvd", "waiter", "tray-untuned")
FE_CHECKED = ("tray", "upright")  # the README's FE transient column


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--plan-only", action="store_true", help="no MuJoCo, no FE transient")
    parser.add_argument(
        "--simulate",
        nargs="+",
        choices=METHODS,
        default=METHODS,
        help="rows run in MuJoCo (default all)",
    )
    parser.add_argument("--no-fe", action="store_true", help="no FE transient")
    args = parser.parse_args()

    model = st.load_model("martini")  # identified with the defaults and cached
    print(
        "| method | L_T [mm] | linear check: residual | MuJoCo: residual / peak | FE: residual / peak |"
    )
    print("|---|---|---|---|---|")
    for method in METHODS:
        plan = st.plan(model, method=method)  # 0.45 m in 1.6 s, m_T 0.3 kg, L_P 0.234 m, N' = 2
        length = "–" if plan.tray_length is None else f"{plan.tray_length * 1e3:.1f}"
        linear = f"{plan.summary.residual_elevation_mm:.3g}"
        mujoco = fe = ""
        if not args.plan_only and method in args.simulate:
            metrics = st.run_episode(model, plan).metrics
            mujoco = f"{metrics.residual_elevation_mm:.2g} / {metrics.peak_elevation_mm:.3g}"
            if method in FE_CHECKED and not args.no_fe:
                check = st.validate(model, st.plan(model, method=method, sample_rate=1000.0))
                fe = f"{check.metrics.residual_elevation_mm:.2g} / {check.metrics.peak_elevation_mm:.3g}"
        print(f"| {method} | {length} | {linear} | {mujoco} | {fe} |")


if __name__ == "__main__":
    main()
