"""Command-line value types that refuse what ``float()`` and ``int()`` quietly accept.

``float('nan')``, ``float('inf')`` and ``float('1_6') == 16`` are all valid Python, and all wrong
on a command line. The types here refuse them with one sentence (argparse prefixes the option), and
:func:`harden` swaps them in for every option a command declared with ``type=float`` or
``type=int``, so a new option is safe even when its author forgot. Shared by every command (and by
``control.plan_options``), hence at the package root.
"""

from __future__ import annotations

import argparse
import math
from collections.abc import Callable


def _checked_text(text: str, kind: str) -> str:
    if "_" in text:
        raise argparse.ArgumentTypeError(f"expected {kind}, not {text!r} (no '_' separators)")
    return text.strip()


def finite_float(text: str) -> float:
    """A finite number: no NaN, no inf, no '1_6'."""
    try:
        value = float(_checked_text(text, "a number"))
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, not {text!r}") from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"expected a finite number, not {text!r}")
    return value + 0.0  # -0.0 is 0 (it was printed and written as '-0')


def whole_number(text: str) -> int:
    """A whole number written in digits (no '1_6', no '1e3')."""
    try:
        return int(_checked_text(text, "a whole number"))
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a whole number, not {text!r}") from None


def positive_float(text: str) -> float:
    """A finite number > 0."""
    value = finite_float(text)
    if not value > 0:
        raise argparse.ArgumentTypeError(f"expected a positive number, not {text!r}")
    return value


def non_negative_float(text: str) -> float:
    """A finite number ≥ 0."""
    value = finite_float(text)
    if value < 0:
        raise argparse.ArgumentTypeError(f"expected zero or a positive number, not {text!r}")
    return value


def positive_int(text: str) -> int:
    """A whole number ≥ 1."""
    value = whole_number(text)
    if value < 1:
        raise argparse.ArgumentTypeError(f"expected a whole number of at least 1, not {text!r}")
    return value


def list_of(item: Callable[[str], float]) -> Callable[[str], list[float]]:
    """A comma-separated list of ``item`` values (at least one), e.g. ``list_of(finite_float)``."""

    def parse(text: str) -> list[float]:
        words = [w for w in text.split(",") if w.strip()]
        if not words:
            raise argparse.ArgumentTypeError(f"expected comma-separated numbers, not {text!r}")
        return [item(w) for w in words]

    parse.__name__ = f"list_of_{item.__name__}"
    return parse


float_list = list_of(finite_float)
"""Comma-separated finite numbers."""

_HARDENED: dict[object, Callable[[str], object]] = {float: finite_float, int: whole_number}


def harden(parser: argparse.ArgumentParser) -> None:
    """Make every ``type=float`` / ``type=int`` option of ``parser`` refuse NaN, inf and '1_6'."""
    for action in parser._actions:
        if action.type in _HARDENED:
            action.type = _HARDENED[action.type]
