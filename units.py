"""The units of the numbers in every file the command line writes: one table for all of them.

A JSON document states them once in its ``units`` object, a CSV in its ``# units:`` line: pattern ->
unit, for the patterns its numbers match (:func:`units_of`). A pattern names a field (the key of the
number, or of the list holding it), or its dotted path with ``*`` for any part (``methods.*.fill.*``);
``a, b`` lists alternatives. The same field has the same unit in every file: SI lengths [m], times
[s], masses [kg] and angles [rad] (never degrees), except the wall elevations and the small lengths
and angles whose name ends in their unit (``_mm``, ``_mrad``); ``1`` is a ratio, count or relative
error.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from fnmatch import fnmatchcase
from typing import Any

VOCABULARY = frozenset(
    {
        "m", "mm", "m^3", "s", "ns", "kg", "kg m", "kg m^2", "kg/m^3", "rad", "mrad", "Hz",
        "m/s", "m/s^2", "m/s^3", "rad/s", "rad/s^2", "rad/s^3", "m/rad", "N", "N m", "1",
    }
)  # fmt: skip
"""Every unit a file may state."""

FIELD_UNITS: dict[str, str | list[str] | dict[str, str]] = {
    # suffixes naming the unit
    "*_mm": "mm",
    "*_mrad": "mrad",
    "*_hz": "Hz",
    "*_rad_s": "rad/s",
    "*_rad_s2": "rad/s^2",
    "*_rad, *_rad_*": "rad",
    "*_seconds, *_s": "s",
    "*_ratio, *_ratio_*": "1",
    "*nrmse*, *_rms, *_rms_per_pendulum, *real_time_factor": "1",
    # lengths, times, masses, angles and their rates
    "distance, pivot_distance, pivot_height, tray_length, tray_length_roots, path_length": "m",
    "fill_height, free_surface_radius, centre_of_mass_depth, radius, tracked_point_height": "m",
    "mesh_size, length, pendulum_length, L, l, points, x_P, x_O, y_O, z_O": "m",
    "*centre_of_mass_depth.*": "m",
    "t, duration, hold, time_step, shift, coarse_shift, decay_window, sec": "s",
    "nanosec": "ns",
    "tray_mass, liquid_mass, m": "kg",
    "I": "kg m^2",
    "density": "kg/m^3",
    "volume": "m^3",
    "g, max_acceleration, max_vertical_acceleration, xdd_P": "m/s^2",
    "xd_P": "m/s",
    "max_pitch, sim_max_pitch, max_tilt, turn, phi, phi_[0-9]*, phi_x, phi_y, yaw, positions, q_*": "rad",
    "max_joint_speed, phid, velocities, qd_*": "rad/s",
    "phidd, accelerations, qdd_*": "rad/s^2",
    "sample_rate": "Hz",
    "max_force_n": "N",
    "max_torque_nm": "N m",
    "C": "m/rad",
    "D": "m",
    "identification.scales.s": ["kg", "kg m", "kg m^2"],  # H_xx, H_xφ, H_φφ
    # residual slosh of the robustness curves: per method, error kind and damping ratio
    "methods.*.frequency.*, methods.*.fill.*": "mm",
    "fill_frequency_shift, frequency_errors, methods.*.insensitivity.*": "1",
    "error": {"frequency": "1", "fill_mm": "mm"},  # the robustness table's error, by its kind
    "*fastest_bound.value, *fastest_bound.limit": {  # the limit of plan --fastest, by its name
        "pitch": "rad",
        "acceleration": "m/s^2",
        "deviation": "mm",
        "pendulum angle": "rad",
        "residual elevation": "mm",
        "speed of *": "rad/s",
        "torque of *": "N m",
    },
    # ratios, counts, coefficients
    "alpha, damping, damping_ratios, stokes_damping, mikishev_dorozhkin_damping": "1",
    "decay_damping_measured, damping_model, alignment_correlation, speed_margin": "1",
    "control_modes, pendulums, n_pendulums, traces, dofs, fe_dofs, iterations, azimuthal_order": "1",
    "hautus_residual, hautus_margin, flat_output_coefficients, reciprocity, objective": "1",
    "*_participation, *singular_value*, *relative_errors*, *weakest_direction.*": "1",
}
"""Pattern -> unit of every number the command line writes (a list: per element; a mapping: by the
row's ``kind``, or the bound's ``name``)."""


def _alternatives(pattern: str) -> list[str]:
    return [p.strip() for p in pattern.split(",")]


def pattern_of(name: str, path: str, units: Mapping[str, Any] = FIELD_UNITS) -> str | None:
    """The first pattern of ``units`` that a number at field ``name`` (dotted ``path``) matches."""
    for pattern in units:
        if any(fnmatchcase(name, p) or fnmatchcase(path, p) for p in _alternatives(pattern)):
            return pattern
    return None


def unit_of(name: str, units: Mapping[str, Any] = FIELD_UNITS) -> Any:
    """The unit a ``units`` object (a file's, or the table) gives the field ``name``, or None."""
    pattern = pattern_of(name, name, units)
    return None if pattern is None else units[pattern]


def numbers(value: Any, name: str = "", path: str = "") -> Iterator[tuple[str, str]]:
    """(field, dotted path) of every number in a JSON-ready value; a list's numbers take its key."""
    if isinstance(value, dict):
        for key, item in value.items():
            yield from numbers(item, str(key), f"{path}.{key}" if path else str(key))
    elif isinstance(value, list | tuple):
        for item in value:
            yield from numbers(item, name, path)
    elif isinstance(value, int | float) and not isinstance(value, bool):
        yield name, path


def units_of(record: Mapping[str, Any]) -> dict[str, Any]:
    """The ``units`` object of a record: the patterns of :data:`FIELD_UNITS` its numbers match, in
    the table's order."""
    fields = set(numbers(dict(record)))  # each distinct field matched once, not each number
    used = {pattern_of(name, path) for name, path in fields}
    return {pattern: unit for pattern, unit in FIELD_UNITS.items() if pattern in used}


def column_units(columns: list[str], header: Mapping[str, Any] | None = None) -> dict[str, Any]:
    """The ``# units`` of a CSV: those of its columns and of the numbers in its other header lines."""
    return units_of({**(header or {}), **{column: 0.0 for column in columns}})
