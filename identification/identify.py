"""The identification pipeline: container -> FE -> modes -> harmonic data -> fit -> pendulum model.

(Being built: until the FE model lands, identifying a container is refused with an InputError.)
"""

from __future__ import annotations

from dataclasses import dataclass

from .errors import InputError
from .pendulum_model import PendulumModel


@dataclass(frozen=True)
class IdentificationResult:
    """The identified model and what the identification saw."""

    model: PendulumModel


def identify(container: str, n_pendulums: int = 3) -> IdentificationResult:
    """Identify the N-pendulum model of a container preset or file."""
    raise InputError(
        f"Cannot identify the container {container!r} yet: the FE model is not available; "
        "give a pendulum-model JSON instead."
    )
