"""The plan figures: a title, every line labelled, the wall elevation drawn, the residual bars naming
their mode; ``Plan.plot`` writes a real PNG (matplotlib Agg)."""

from __future__ import annotations

import pytest

from sloshtray.control.plan_plot import comparison_figure, plan_figure
from sloshtray.control.planner import plan_maneuver
from sloshtray.identification.analytic import cylinder_model


@pytest.fixture(scope="module")
def plans():
    model = cylinder_model(0.04, 0.05, 3)
    methods = ("tray", "upright")
    return model, [plan_maneuver(model, method=m, duration=1.6, sample_rate=200) for m in methods]


def _lines(fig):
    return [line for ax in fig.axes for line in ax.get_lines()]


def test_one_plan_has_a_title_labelled_lines_and_the_wall_elevation(plans):
    model, (plan, _) = plans
    fig = plan_figure(model, plan)
    assert fig.get_suptitle().startswith("Planned move: tray")
    assert all(not line.get_label().startswith("_") for line in _lines(fig))
    assert "wall" in fig.axes[-1].get_ylabel()
    assert len(fig.axes) == 2 + model.n_pendulums + 1


def test_the_comparison_names_the_mode_of_each_residual_bar(plans, tmp_path):
    model, compared = plans
    fig = comparison_figure(model, compared)
    assert fig.get_suptitle().startswith("Methods compared")
    assert all(not line.get_label().startswith("_") for line in _lines(fig))
    bars = [tick.get_text() for tick in fig.axes[-1].get_xticklabels()]
    assert all("(mode " in name for name in bars), bars
    compared[0].plot(str(tmp_path / "both.png"), model, compare=compared[1:])  # `plan --plot`'s
    assert (tmp_path / "both.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
