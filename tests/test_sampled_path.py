"""A task along a sampled path (a path CSV): the deviation is measured from the user's samples.

The samples: 0.1 m along x, a sharp right-angle corner, 0.1 m along y, every mm. The smooth fit
(control/task/path.py) must cut the corner; the container's deviation the plan reports and holds
within the tolerance is its distance from the samples' polyline (here the two segments,
computed analytically), so the fit's cut is counted, and a tolerance below the fit's own cut is
refused in one sentence (also when set afterwards, as ``--tolerance`` does).
"""

import os
import subprocess
import sys
from dataclasses import replace

import numpy as np
import pytest

from sloshtray.control.task.path import fitted_to_samples, polyline_distance
from sloshtray.control.task.spatial_plan import plan_task
from sloshtray.control.task.task import task_from_mapping
from sloshtray.errors import InputError
from sloshtray.identification.model_source import load_model

CORNER = np.array([0.35, 0.0, 0.2])


def _corner_samples() -> np.ndarray:
    a = np.linspace(0.0, 0.1, 101)
    xy = np.concatenate([np.column_stack([a - 0.1, 0 * a]), np.column_stack([0 * a[1:], a[1:]])])
    return np.column_stack([xy, np.zeros(len(xy))]) + CORNER


def _corner_task(tmp_path, tolerance):
    samples = _corner_samples()
    rows = [f"{0.01 * k:.2f},{x:.17g},{y:.17g},{z:.17g}" for k, (x, y, z) in enumerate(samples)]
    (tmp_path / "corner.csv").write_text("t,x,y,z\n" + "\n".join(rows) + "\n")
    fields = {"path": "corner.csv", "duration": 2.0, "tolerance": tolerance}
    return task_from_mapping(fields, "corner", tmp_path)


def _distance_from_the_corner_segments(points: np.ndarray) -> np.ndarray:
    """Exact distance of points (T, 3) from the two segments of the samples' polyline."""
    d = points - CORNER
    along_x = np.hypot(np.hypot(np.clip(d[:, 0], -0.1, 0.0) - d[:, 0], d[:, 1]), d[:, 2])
    along_y = np.hypot(np.hypot(d[:, 0], np.clip(d[:, 1], 0.0, 0.1) - d[:, 1]), d[:, 2])
    return np.minimum(along_x, along_y)


def test_the_fit_cutting_the_corner_is_measured_and_a_smaller_tolerance_refused(tmp_path):
    fit = fitted_to_samples(_corner_samples())
    curve = fit.spline(np.linspace(0.0, 1.0, 200_001))
    cut = np.linalg.norm(curve - CORNER, axis=1).min()  # the corner's distance from the fit
    assert 2e-3 < cut and fit.fit_deviation == pytest.approx(cut, abs=1e-7)

    with pytest.raises(InputError, match=r"tolerance 2 mm .* 3\.3\d? mm .*'tolerance'"):
        _corner_task(tmp_path, 0.002)
    task = _corner_task(tmp_path, 0.02)
    with pytest.raises(InputError, match="tolerance 1 mm"):
        replace(task, tolerance=0.001)  # as --tolerance sets it

    plan = plan_task(load_model("cylinder49"), task, hold=0.0)
    tr = plan.trajectory
    lift = tr.pivot_height * (1 - tr.tilt_rotation[0, :, 2, 2])
    container = tr.origin[0] - lift[:, None] * np.array([0.0, 0.0, 1.0])
    exact = _distance_from_the_corner_segments(container).max()
    assert plan.summary["max_deviation_mm"] == pytest.approx(exact * 1e3, abs=1e-6)
    from_fit = polyline_distance(container, curve[::20]).max()  # the measure before
    assert exact > from_fit + 1e-4  # the fit's cut adds to the container's own


def test_the_fit_has_the_same_bits_on_any_blas_thread_count():
    """The fit of 3001 samples in two processes, OpenBLAS on one thread and on two: the same
    coefficients to the bit (a dense normal-equation product split its sums by thread)."""
    script = (
        "import hashlib, numpy as np\n"
        "from sloshtray.control.task.path import fitted_to_samples\n"
        "u = np.linspace(0.0, 1.0, 3001)\n"
        "xyz = np.column_stack([0.2 * u, 0.05 * np.sin(6 * u), 0.02 * u * u])\n"
        "print(hashlib.sha256(fitted_to_samples(xyz).spline.c.tobytes()).hexdigest())\n"
    )
    bits = {
        subprocess.run(
            [sys.executable, "-c", script],
            env={**os.environ, "OPENBLAS_NUM_THREADS": threads},
            capture_output=True,
            text=True,
            check=True,
        ).stdout
        for threads in ("1", "2")
    }
    assert len(bits) == 1


def test_the_distance_from_a_polyline_is_exact_to_its_resolution():
    # The point (0.5, 0) lies on the first segment, but its nearest vertex, (0.45, 0.1), ends the
    # last: the segments about that vertex alone would say 0.1 m.
    polyline = np.array([[0, 0, 0], [1, 0, 0], [1, 0.1, 0], [0.45, 0.1, 0]], dtype=float)
    points = np.array([[0.5, 0, 0], [0.5, 0.05, 0], [1.2, 0.05, 0.0]])
    exact = np.array([0.0, 0.05, 0.2])
    assert np.all(np.abs(polyline_distance(points, polyline) - exact) <= 5e-5)


def test_a_few_samples_are_measured_from_their_polyline_too():
    # Ten samples of a right angle: the one polynomial through them swings wide of the corner's
    # two segments; that swing is the fit's deviation (it was reported as 0).
    a = np.linspace(0.0, 0.1, 5)
    samples = np.vstack([np.column_stack([a, 0 * a, 0 * a]), [[0.1, b, 0.0] for b in a[1:] + 0.02]])
    path = fitted_to_samples(samples + CORNER)
    assert samples.shape[0] == 9 and path.fit_deviation > 0.005
    dense = path.dense(4001)
    assert path.fit_deviation == pytest.approx(polyline_distance(dense, samples + CORNER).max())
