"""A small parameter sweep: residual slosh of the tray over tray mass and duration.

python examples/small_sweep.py [--out sweep.csv] [--sim] [--plot maps.png]
"""

import argparse

import numpy as np

import sloshtray as st


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="sweep.csv", help="the CSV (resumed when it exists)")
    parser.add_argument("--sim", action="store_true", help="also run each point in MuJoCo")
    parser.add_argument("--plot", help="heat maps over (tray mass, duration), e.g. maps.png")
    args = parser.parse_args()

    result = st.sweep(
        "martini", tray_masses=[0.1, 0.3, 1.0], durations=[1.2, 1.6], out=args.out, sim=args.sim
    )
    columns = ("tray_mass", "duration", "tray_length_mm", "residual_elevation_mm")
    mass, duration, length, residual = (result.column(c) for c in columns)
    print(f"{'m_T [kg]':>8} {'T [s]':>6} {'L_T [mm]':>9} {'residual [mm]':>14}")
    for row in np.column_stack([mass, duration, length, residual]):
        print(f"{row[0]:8.2f} {row[1]:6.2f} {row[2]:9.2f} {row[3]:14.3e}")
    if args.plot:
        result.plot(args.plot)


if __name__ == "__main__":
    main()
