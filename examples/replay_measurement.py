"""Predict a measured sloshing trace (AntiSloshing data, shipped) and compare with the measurement.

python examples/replay_measurement.py [--stem LE_2D_1] [--plot replay.png]
"""

import argparse
from pathlib import Path

import sloshtray as st

TRACES = Path(st.__file__).parent / "assets" / "data" / "antisloshing" / "traces"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--stem", default="RD_2D_0.3m_6.8s_720deg", help="trace name")
    parser.add_argument("--plot", help="measured against predicted height, e.g. replay.png")
    args = parser.parse_args()

    trajectory = TRACES / f"{args.stem}_trajectory.csv"
    height = TRACES / f"{args.stem}_height.csv"
    result = st.replay(trajectory, height)  # the cylinder49 model, Stokes damping
    comparison = result.comparison
    print(f"trace {comparison.stem}: model f1 = {comparison.model_frequency_hz:.3f} Hz")
    print(
        f"peak height measured {comparison.peak_measured * 1e3:.1f} mm, predicted "
        f"{comparison.peak_predicted * 1e3:.1f} mm; NRMSE during the motion {comparison.nrmse_motion:.2f}"
    )
    for assumption, figures in result.traces[0].sensitivity.items():
        print(f"  {assumption}: peak predicted {figures['peak_predicted_mm']:.1f} mm")
    if args.plot:
        result.plot(args.plot)


if __name__ == "__main__":
    main()
