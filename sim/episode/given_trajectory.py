"""``episode --trajectory CSV``: a container trajectory with its own timing, driven as given.

The file is in the format ``sloshtray replay`` reads (:mod:`sloshtray.sim.replay.measured_trace`:
``t_s,x_m,y_m,z_m,qx,qy,qz,qw``, the container's displacement from its start and its orientation
relative to the start, on a uniform clock) and is checked the same way. The rests before and after
the motion are left out (the episode settles and holds by itself); the container starts at
``start`` and follows the samples as given (orientations relative to the upright glass)
(:func:`~sloshtray.control.task.given_timing.given_timing_plan`), then holds the last pose.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import numpy.typing as npt
from scipy.spatial.transform import Rotation

from sloshtray.control.task.given_timing import given_timing_plan, moving_span
from sloshtray.control.task.spatial_plan import SpatialPlan
from sloshtray.errors import InputError
from sloshtray.identification.pendulum_model import PendulumModel
from sloshtray.sim.replay.measured_trace import read_trajectory, stem_of


def trajectory_plan(
    model: PendulumModel, path: str | Path, start: npt.ArrayLike, hold: float | None = None
) -> SpatialPlan:
    """The plan of the trajectory file ``path`` started at ``start`` (3,) [m], robot base frame."""
    t, displacement, quaternions = read_trajectory(path)
    rotations = Rotation.from_quat(quaternions).as_matrix()
    first, last = moving_span(displacement, rotations)
    if first == last:
        raise InputError(f"The trajectory {str(path)!r} does not move; there is nothing to drive.")
    keep = slice(first, last + 1)
    positions = np.asarray(start, dtype=float) + displacement[keep] - displacement[first]
    return given_timing_plan(
        model, t[keep] - t[first], positions, rotations[keep], name=stem_of(path), hold=hold
    )
