"""sloshtray: serve a water-filled glass with a robot arm, fast, without sloshing.

The whole chain from Python, with the command line's defaults::

    import sloshtray as st

    model = st.load_model("martini")             # FE model -> pendulum model (cached)
    plan = st.plan(model)                        # virtual tray, 0.45 m in 1.6 s
    result = st.run_episode(model, plan)         # UR3e in MuJoCo, mink IK
    print(result.metrics.residual_elevation_mm)  # 0.006521 mm
    st.write_recording("martini.rrd", model, result)

Every result is a frozen dataclass; ``to_record()`` gives the JSON the command line writes. The names
are imported lazily (PEP 562), so ``import sloshtray`` stays fast and pulls in no numerical stack.
"""

from __future__ import annotations

import importlib
from typing import Any

_API: dict[str, str] = {
    "load_container": "sloshtray.identification.geometry.container",
    "load_model": "sloshtray.api",
    "modes": "sloshtray.api",
    "identify": "sloshtray.identification.fit.identify",
    "plan": "sloshtray.api",
    "run_episode": "sloshtray.api",
    "validate": "sloshtray.api",
    "sweep": "sloshtray.api",
    "replay": "sloshtray.api",
    "write_recording": "sloshtray.api",
    "EpisodeOptions": "sloshtray.sim.episode.run",
    "TaskPlacement": "sloshtray.sim.robot.workspace",
    "InputError": "sloshtray.errors",
}
"""Public name -> the module that defines it."""

__all__ = ["__version__", *_API]


def _installed_version() -> str:
    """The installed distribution's version (importlib.metadata is slow to import: only on use)."""
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("sloshtray")
    except PackageNotFoundError:  # a checkout that is not installed
        return "0+unknown"


def __getattr__(name: str) -> Any:
    """Import a public name on first use (PEP 562); ``__version__`` is read on first use too."""
    if name == "__version__":
        globals()[name] = value = _installed_version()
        return value
    module = _API.get(name)
    if module is None:
        raise AttributeError(f"module 'sloshtray' has no attribute {name!r}")
    value = getattr(importlib.import_module(module), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_API) | {"__version__"})
