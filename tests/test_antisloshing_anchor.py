"""The AntiSloshing anchor on one path (the bench tests/benchmarks/bench_antisloshing.py does all six).

``RD_2D_0.3m_6.8s_720deg``: two laps of a circle driven on a Comau arm in 6.8 s with its own timing,
scaled as in the README's table (``bench.SCALE``, into the UR3e's reach). Its geometry re-timed by the
tray in the same duration, both through the same ``cylinder49`` model (linear, both axes): at most
1/20 of the upstream timing's residual and 1/5 of its peak. The upstream timing's linear peak is
checked against the height measured on the real robot (22.1 mm at full size, the data's README), an
independent reference for the measure itself.
"""

import importlib.util
from pathlib import Path

import pytest

from sloshtray.identification.model_source import load_model

_BENCH = Path(__file__).parent / "benchmarks" / "bench_antisloshing.py"
_spec = importlib.util.spec_from_file_location("bench_antisloshing", _BENCH)
bench = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(bench)


@pytest.fixture(scope="module")
def circle():
    return bench.compare(load_model("cylinder49"), "RD_2D_0.3m_6.8s_720deg", bench.SCALE)


def test_the_tray_retiming_of_a_driven_circle_meets_the_bars(circle):
    assert circle["duration"] == pytest.approx(6.79, abs=0.01)
    assert circle["ours_residual"] <= circle["theirs_residual"] / 20
    assert circle["ours_peak"] <= circle["theirs_peak"] / 5


def test_the_upstream_timing_peaks_near_the_measured_height(circle):
    # linear: the peak scales with the path; 22.1 mm measured at full size (scale 1)
    assert circle["theirs_peak"] / bench.SCALE == pytest.approx(22.1, rel=0.15)
