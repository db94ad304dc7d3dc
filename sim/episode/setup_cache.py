"""The episode setups (MuJoCo scene, IK model) kept by content, so one glass is composed once.

Composing them (glass mesh, MJCF composition, two compiles) costs more than a whole episode's physics,
and a sweep or ``plan --fastest`` runs many episodes on one glass. The key is the content: the pendulum
model's JSON record, the wall profile, the physics rate, the glass options, the damping ratios and the
robot (its flange site and its MJCF files).
Each episode resets the scene's state before use (``Scene.set_joint_positions``), so a reused setup
gives the same numbers as a fresh one.
"""

from __future__ import annotations

import hashlib
import json
from collections import OrderedDict
from collections.abc import Callable
from dataclasses import astuple
from typing import Any, TypeVar

import numpy as np
import numpy.typing as npt

from sloshtray.identification.model_json import model_to_dict
from sloshtray.identification.pendulum_model import PendulumModel
from sloshtray.sim.episode.glass_part import GlassOptions
from sloshtray.sim.robot.description import RobotDescription

CACHE_SIZE = 4  # setups kept (a sweep over a handful of damping settings reuses all of them)

Setup = TypeVar("Setup")
Key = TypeVar("Key")
Value = TypeVar("Value")
_CACHE: OrderedDict[str, Any] = OrderedDict()


def setup_key(
    model: PendulumModel,
    inner_profile: npt.ArrayLike,
    physics_rate: float,
    glass: GlassOptions,
    damping_ratios: npt.ArrayLike | None,
    robot: RobotDescription,
) -> str:
    """A content hash of what an episode setup is built from (the robot: its files' content)."""
    profile = np.asarray(inner_profile, dtype=float).tolist()
    damping = None if damping_ratios is None else np.asarray(damping_ratios, float).tolist()
    arm = [
        robot.flange_site,
        *(hashlib.sha256(p.read_bytes()).hexdigest() for p in (robot.mjcf_path, robot.scene_path)),
    ]
    text = json.dumps(
        [model_to_dict(model), profile, float(physics_rate), astuple(glass), damping, arm],
        sort_keys=True,
    )
    return hashlib.sha256(text.encode()).hexdigest()


def cached_setup(key: str, compose: Callable[[], Setup]) -> Setup:
    """The setup stored under ``key``, composed (and stored) when there is none."""
    return kept(_CACHE, key, compose, CACHE_SIZE)


def kept(
    store: OrderedDict[Key, Value], key: Key, compose: Callable[[], Value], size: int
) -> Value:
    """``store[key]``, composed and stored when missing; the store keeps the ``size`` last used.

    The one cache of the episodes: the setups by content here, and each setup's start
    configurations (``EpisodeSetup.start_configuration``), which live and go with their setup; a
    sweep keeps its trayless episodes' cells with it too (``sweep.point``)."""
    if key in store:
        store.move_to_end(key)
        return store[key]
    value = compose()
    store[key] = value
    while len(store) > size:
        store.popitem(last=False)
    return value


def clear_setups() -> None:
    """Forget every stored setup, their start configurations with them (benchmarks and tests time
    and solve them afresh this way)."""
    _CACHE.clear()
