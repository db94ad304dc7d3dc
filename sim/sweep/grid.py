"""The points of a parameter sweep: parsing value lists and forming their Cartesian product."""

from __future__ import annotations

import argparse
import itertools
from dataclasses import dataclass

import numpy as np

from sloshtray.arguments import finite_float, positive_int
from sloshtray.errors import InputError
from sloshtray.lengths import check_length

MAX_LIST_LENGTH = 10_000
"""Values one sweep list may hold (the grid is the product of the lists; see MAX_POINTS)."""

MAX_POINTS = 100_000
"""Points one sweep may have: at a plan's ~0.1 s each, a day of one core."""


@dataclass(frozen=True)
class SweepPoint:
    """One maneuver of a sweep: the inputs of `plan_maneuver` that the sweep varies."""

    tray_mass: float  # [kg]
    duration: float  # [s]
    distance: float  # [m]
    pivot_height: float  # [m]
    method: str

    def cells(self) -> dict[str, float | str]:
        """The inputs as the CSV row holds them (INPUT_COLUMNS): lengths in mm, as in every table."""
        return {
            "tray_mass": self.tray_mass,
            "duration": self.duration,
            "distance_mm": self.distance * 1e3,
            "pivot_height_mm": self.pivot_height * 1e3,
            "method": self.method,
        }

    def key(self) -> str:
        """A stable text key for resuming: the inputs as they are written to the CSV."""
        return "|".join(format_value(v) for v in self.cells().values())


INPUT_COLUMNS: tuple[str, ...] = (
    "tray_mass",
    "duration",
    "distance_mm",
    "pivot_height_mm",
    "method",
)


def format_value(value: float | str) -> str:
    """The CSV text of an input: floats with repr precision, so a re-read round-trips exactly."""
    return repr(float(value)) if not isinstance(value, str) else value


def parse_number_list(text: str, option: str, *, positive: bool = False) -> list[float]:
    """`0.1,0.3,1` or `start:stop:count` (count points, both ends included) -> floats.

    With `positive`, a value at or below zero (a negative tray mass, say) is refused before any point
    is computed, rather than recorded as a failed row.
    """
    text = text.strip()
    try:
        if ":" in text:
            parts = text.split(":")
            if len(parts) != 3:
                raise ValueError
            start, stop = finite_float(parts[0]), finite_float(parts[1])
            count = positive_int(parts[2])
            if not np.isfinite(stop - start):  # 'lists nan', from linspace's overflow
                raise ValueError
            values = None if count > MAX_LIST_LENGTH else np.linspace(start, stop, count).tolist()
        else:
            values = [finite_float(v) for v in text.split(",") if v.strip()]
    except (ValueError, argparse.ArgumentTypeError):
        raise InputError(
            f"The option {option} needs comma-separated numbers or start:stop:count, not {text!r}."
        ) from None
    if values is None or len(values) > MAX_LIST_LENGTH:
        raise InputError(
            f"The option {option} asks for more than {MAX_LIST_LENGTH} values, the most a sweep "
            "list holds."
        )
    if not values:
        raise InputError(f"The option {option} lists no value.")
    if positive:
        for value in values:
            if value <= 0.0:
                raise InputError(
                    f"The option {option} lists {value!r}; its values must be positive."
                )
    return values


def parse_method_list(text: str, known: tuple[str, ...]) -> list[str]:
    """Comma-separated planner methods, each one of `known`."""
    methods = [m.strip() for m in text.split(",") if m.strip()]
    for method in methods:
        if method not in known:
            raise InputError(
                f"The option --method lists {method!r}, which is not one of {', '.join(known)}."
            )
    if not methods:
        raise InputError("The option --method lists no method.")
    return methods


def sweep_points(
    tray_masses: list[float],
    durations: list[float],
    distances: list[float],
    pivot_heights: list[float],
    methods: list[str],
) -> list[SweepPoint]:
    """The Cartesian product of the value lists, in a fixed order (method, distance, pivot, m_T, T);
    a value listed twice is one point."""
    tray_masses, durations, distances, pivot_heights, methods = (
        list(dict.fromkeys(values))
        for values in (tray_masses, durations, distances, pivot_heights, methods)
    )
    for option, values in (("--distance", distances), ("--pivot-height", pivot_heights)):
        check_length(option, values)
    count = len(tray_masses) * len(durations) * len(distances) * len(pivot_heights) * len(methods)
    if count > MAX_POINTS:
        raise InputError(
            f"The sweep has {count} points (the product of its lists); at most {MAX_POINTS} are "
            "allowed: split it into several sweeps on one --out, which resumes."
        )
    return [
        SweepPoint(tray_mass=m, duration=t, distance=d, pivot_height=p, method=method)
        for method, d, p, m, t in itertools.product(
            methods, distances, pivot_heights, tray_masses, durations
        )
    ]
