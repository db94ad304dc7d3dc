"""Reading and writing the pendulum-model JSON of DESIGN.md (schema ``sloshtray.pendulum-model/1``)."""

from __future__ import annotations

import json
import math
import os
from pathlib import Path
from typing import Any

import numpy as np

from sloshtray.errors import InputError
from sloshtray.files import write_json
from sloshtray.identification.model_schema import schema_problems
from sloshtray.identification.pendulum_model import (
    ElevationOutput,
    FrozenMass,
    Pendulum,
    PendulumModel,
)

SCHEMA = "sloshtray.pendulum-model/1"


def model_to_dict(model: PendulumModel) -> dict[str, Any]:
    """The JSON-ready record of a model; per-pendulum frequency added for the reader's convenience."""
    record: dict[str, Any] = {
        "schema": SCHEMA,
        "container": {
            **model.container,
            "density": model.density,
            "g": model.g,
        },
        "frozen_mass": {"m": model.frozen.m, "L": model.frozen.L, "I": model.frozen.I},
        "pendulums": [
            {"m": p.m, "L": p.L, "l": p.l, "frequency_hz": float(w / (2 * math.pi))}
            for p, w in zip(model.pendulums, model.natural_frequencies, strict=True)
        ],
        "identification": model.identification,
    }
    if model.elevation is not None:
        record["elevation_output"] = {
            "points": model.elevation.points.tolist(),
            "C": model.elevation.C.tolist(),
            "D": model.elevation.D.tolist(),
        }
    return record


def model_from_dict(record: Any, subject: str = "The model JSON") -> PendulumModel:
    """Build a model from its JSON record, checked whole against the schema first
    (:func:`~sloshtray.identification.model_schema.schema_problems`): any problem is an InputError
    that names every bad field."""
    problems = schema_problems(record, SCHEMA)
    if problems:
        raise InputError(f"{subject} is not a valid pendulum model: {'; '.join(problems)}.")
    container = record["container"]
    pendulums = tuple(Pendulum(p["m"], p["L"], p["l"]) for p in record["pendulums"])
    frozen = record["frozen_mass"]
    elevation = None
    if "elevation_output" in record:
        out = record["elevation_output"]
        elevation = ElevationOutput(
            points=np.asarray(out["points"], dtype=float),
            C=np.asarray(out["C"], dtype=float),
            D=np.asarray(out["D"], dtype=float),
        )
    known = {"density", "g"}
    return PendulumModel(
        frozen=FrozenMass(frozen["m"], frozen["L"], frozen["I"]),
        pendulums=pendulums,
        density=float(container["density"]),
        g=float(container["g"]),
        elevation=elevation,
        container={k: v for k, v in container.items() if k not in known},
        identification=dict(record.get("identification", {})),
    )


def write_model(model: PendulumModel, path: str | os.PathLike[str], *, now: bool = False) -> None:
    """Write the model JSON atomically (``now``: see :func:`sloshtray.files.atomic_output`)."""
    write_json(path, model_to_dict(model), schema=SCHEMA, now=now)


def read_model(path: str | os.PathLike[str]) -> PendulumModel:
    """Read a model JSON; a missing file, bad JSON or a bad field is an InputError naming it."""
    path = Path(path)
    if path.is_dir():
        raise InputError(f"The model file '{path}' is a folder, not a model JSON.")
    try:
        raw = path.read_bytes()
    except OSError as exc:
        raise InputError(f"Cannot read the model file '{path}': {exc.strerror}.") from exc
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise InputError(
            f"The model file '{path}' is not UTF-8 text (byte 0x{raw[exc.start]:02x} at offset "
            f"{exc.start})."
        ) from None
    try:
        record = json.loads(text, parse_constant=_refuse_constant)
    except json.JSONDecodeError as exc:
        raise InputError(
            f"The model file '{path}' is not valid JSON (line {exc.lineno}, column {exc.colno})."
        ) from exc
    except ValueError as exc:
        raise InputError(f"The model file '{path}' {exc}.") from None
    return model_from_dict(record, f"The model file '{path}'")


def _refuse_constant(name: str) -> None:
    raise ValueError(f"holds {name}, which is not a number JSON allows")
