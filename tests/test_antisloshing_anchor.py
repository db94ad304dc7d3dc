"""The AntiSloshing anchor on its hardest path (the bench tests/benchmarks/bench_antisloshing.py does all six).

``TRD_3D_0.3m_3s_270deg``: an arc with a 14.6 mm-radius bend (at the README table's scale,
``bench.SCALE``, into the UR3e's reach) and a translation, driven on a Comau arm in 3 s with its own
timing, which slows to 0.11 m/s in the bend. Its geometry re-timed by the tray in the same duration on
the path time law (control/task/path_time_law.py), both through the same ``cylinder49`` model (linear,
both axes): at most 1/20 of the upstream timing's residual and 1/5 of its peak; the mode the tray does
not control (mode 3) is the residual's only part, and it ends below the cruise law's at the same
duration. The upstream timing's linear peak of the circle ``RD_2D_0.3m_6.8s_720deg`` is checked
against the height measured on the real robot (22.1 mm at full size, the data's README), an
independent reference for the measure itself.
"""

import importlib.util
from dataclasses import replace
from pathlib import Path

import pytest

from sloshtray.control.task.spatial_plan import plan_task
from sloshtray.identification.model_source import load_model

_BENCH = Path(__file__).parent / "benchmarks" / "bench_antisloshing.py"
_spec = importlib.util.spec_from_file_location("bench_antisloshing", _BENCH)
bench = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(bench)


@pytest.fixture(scope="module")
def model():
    return load_model("cylinder49")


def test_the_tray_retiming_of_a_driven_bend_meets_the_bars(model):
    theirs, task = bench.upstream(model, "TRD_3D_0.3m_3s_270deg", bench.SCALE)
    assert theirs.duration == pytest.approx(3.0, abs=0.01)
    ours = plan_task(model, task, sample_rate=theirs.sample_rate, hold=bench.hold_time(model))
    cruise = plan_task(
        model, replace(task, ramp=0.25), sample_rate=theirs.sample_rate, hold=bench.hold_time(model)
    )
    theirs_peak, theirs_residual = bench.linear_figures(model, theirs)
    ours_peak, ours_residual = bench.linear_figures(model, ours)
    assert ours_residual <= theirs_residual / 20
    assert ours_peak <= theirs_peak / 5
    modes = ours.summary["residual_rad"]
    assert max(modes[:2]) < 1e-6 * modes[2]
    assert modes[2] < 0.25 * cruise.summary["residual_rad"][2]


def test_the_upstream_timing_peaks_near_the_measured_height(model):
    theirs, _ = bench.upstream(model, "RD_2D_0.3m_6.8s_720deg", bench.SCALE)
    # linear: the peak scales with the path; 22.1 mm measured at full size (scale 1)
    assert bench.linear_figures(model, theirs)[0] / bench.SCALE == pytest.approx(22.1, rel=0.15)
