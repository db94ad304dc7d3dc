"""What every figure must show, checked on the built matplotlib Figure (no PNG needed)."""

from __future__ import annotations


def assert_titled_and_labelled(fig, title: str) -> None:
    """The figure's title starts with ``title``; every axes has a y label; every line, and every
    bar group of an axes holding several, is labelled and shown in its axes' legend."""
    shown = fig.get_suptitle() or fig.axes[0].get_title()
    assert shown.startswith(title), shown
    for ax in fig.axes:
        if ax.get_label() == "<colorbar>":
            continue
        assert ax.get_ylabel(), f"an axes of '{shown}' has no y label"
        labels = [line.get_label() for line in ax.get_lines()]
        if len(ax.containers) > 1:
            labels += [bars.get_label() for bars in ax.containers]
        assert all(not label.startswith("_") for label in labels), (shown, labels)
        if labels:
            legend = ax.get_legend()
            assert legend is not None, f"an axes of '{shown}' has lines but no legend"
            missing = set(labels) - {text.get_text() for text in legend.get_texts()}
            assert not missing, (shown, missing)
