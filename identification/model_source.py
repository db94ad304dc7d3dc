"""Resolve the MODEL argument of every command: a pendulum-model JSON, or a container to identify.

DESIGN.md: "MODEL is a pendulum-model JSON or a CONTAINER (then it is identified first and cached)".
A spec ending in ``.json`` is read as a model file; anything else is a container preset name or a
container file, identified with the default settings (the result is cached, so only the first call
pays for the FE analysis).
"""

from __future__ import annotations

from pathlib import Path

from .model_json import read_model
from .pendulum_model import PendulumModel


def is_model_file(spec: str) -> bool:
    """True when ``spec`` names a pendulum-model JSON rather than a container."""
    return Path(spec).suffix.lower() == ".json"


def load_model(spec: str, n_pendulums: int = 3) -> PendulumModel:
    """The pendulum model named by ``spec``: read from its JSON, or identified from a container.

    ``n_pendulums`` only applies to a container; a model file keeps the pendulums it has.
    Bad input (missing file, malformed JSON, unknown container) raises InputError.
    """
    if is_model_file(spec):
        return read_model(spec)
    from .identify import identify  # the FE stack is imported only when a container is given

    return identify(spec, n_pendulums=n_pendulums).model
