"""The plan figures: a title, every line labelled, the wall elevation drawn, the residual bars naming
their mode; ``Plan.plot`` writes a real PNG (matplotlib Agg)."""

from __future__ import annotations

import numpy as np
import pytest
from figure_checks import assert_titled_and_labelled

from sloshtray.control.plan_plot import comparison_figure, plan_figure
from sloshtray.control.planner import plan_maneuver
from sloshtray.identification.analytic import cylinder_model


@pytest.fixture(scope="module")
def plans():
    model = cylinder_model(0.04, 0.05, 3)
    methods = ("tray", "upright")
    return model, [plan_maneuver(model, method=m, duration=1.6, sample_rate=200) for m in methods]


def test_one_plan_has_a_title_labelled_lines_and_the_wall_elevation(plans):
    model, (plan, _) = plans
    fig = plan_figure(model, plan)
    assert_titled_and_labelled(fig, "Planned move: tray")
    assert "wall" in fig.axes[-1].get_ylabel()
    assert len(fig.axes) == 2 + model.n_pendulums + 1
    # angles in rad, like every table and file (issue 11): the pitch and each pendulum as planned
    angles = [plan.trajectory.phi, *plan.trajectory.angles.T]
    for ax, expected in zip(fig.axes[1 : 2 + model.n_pendulums], angles, strict=True):
        assert ax.get_ylabel().endswith("[rad]"), ax.get_ylabel()
        np.testing.assert_array_equal(ax.get_lines()[0].get_ydata(), expected)


def test_the_comparison_names_the_mode_of_each_residual_bar(plans, tmp_path):
    model, compared = plans
    fig = comparison_figure(model, compared)
    assert_titled_and_labelled(fig, "Methods compared")
    bars = [tick.get_text() for tick in fig.axes[-1].get_xticklabels()]
    assert all("(mode " in name for name in bars), bars
    assert [ax.get_ylabel()[-5:] for ax in fig.axes[1:3]] == ["[rad]", "[rad]"]
    compared[0].plot(str(tmp_path / "both.png"), model, compare=compared[1:])  # `plan --plot`'s
    assert (tmp_path / "both.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_the_figure_check_refuses_an_unlabelled_line_or_a_missing_legend():
    from sloshtray.figures import pyplot

    fig, ax = pyplot().subplots()
    fig.suptitle("A figure")
    ax.set_ylabel("y")
    ax.plot([0, 1], [0, 1])
    with pytest.raises(AssertionError):
        assert_titled_and_labelled(fig, "A figure")
    ax.lines[0].set_label("a line")
    with pytest.raises(AssertionError, match="no legend"):
        assert_titled_and_labelled(fig, "A figure")
    ax.legend()
    assert_titled_and_labelled(fig, "A figure")
