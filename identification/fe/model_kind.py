"""Which FE discretisation a container gets by default (light: no FE stack, for a cached model)."""

from __future__ import annotations

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from sloshtray.identification.geometry.container import Container


def default_model_kind(container: Container) -> str:
    """The FE discretisation a container gets unless asked otherwise: axisymmetric where it can be."""
    return "axisymmetric" if container.kind == "axisymmetric" else "3d"
