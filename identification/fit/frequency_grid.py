"""The frequency set 𝒩 of the fit (14), chosen as the paper recommends (Sect. 5.3), or given by the user.

Automatic choice: all frequencies up to a frequency of interest a little above the N-th excitable
mode, points about evenly spaced in f² (as in Fig. 7), and bands around the undamped peaks left
out (a fit through the poles is dominated by the few points next to them). The band below the first
mode the model leaves out is twice as wide: points at 8-16 % below it biased the box's m_2 by 4 %
and its wall elevation output by 6 %.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

from sloshtray.errors import InputError

DEFAULT_COUNT = 60  # points before the bands are removed
DEFAULT_BAND = 0.08  # half-width of a left-out band, relative to the peak frequency
DEFAULT_MARGIN = 0.10  # the frequency of interest lies this much (relative) above the N-th mode
MAX_FREQUENCY_HZ = 1e4  # far above any sloshing mode of a glass (ω² of 1e308 Hz overflowed)


@dataclass(frozen=True)
class FrequencyGrid:
    """The fit frequencies [Hz], the frequency of interest and the left-out bands [Hz]."""

    frequencies_hz: np.ndarray
    fmax_hz: float
    excluded_bands_hz: tuple[tuple[float, float], ...] = ()
    automatic: bool = True

    @property
    def omega(self) -> np.ndarray:
        """The fit frequencies as angular frequencies [rad/s]."""
        return 2 * np.pi * self.frequencies_hz

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready record for the model's ``identification`` section."""
        return {
            "automatic": self.automatic,
            "fmax_hz": self.fmax_hz,
            "excluded_bands_hz": [list(b) for b in self.excluded_bands_hz],
            "frequencies_hz": self.frequencies_hz.tolist(),
        }


def default_fmax_hz(
    peaks_hz: npt.ArrayLike, top_mode_hz: float, margin: float = DEFAULT_MARGIN
) -> float:
    """A little above the N-th pendulum mode ``top_mode_hz``, at most halfway to the next peak [Hz]."""
    peaks = np.asarray(peaks_hz, dtype=float)
    fmax = top_mode_hz * (1 + margin)
    above = peaks[peaks > top_mode_hz * (1 + 1e-9)]
    if above.size:
        fmax = min(fmax, 0.5 * (top_mode_hz + float(above.min())))
    return float(fmax)


def automatic_grid(
    peaks_hz: npt.ArrayLike,
    top_mode_hz: float,
    fmax_hz: float | None = None,
    count: int = DEFAULT_COUNT,
    band: float = DEFAULT_BAND,
) -> FrequencyGrid:
    """Points evenly spaced in f² on (0, fmax], without the bands |f − f_i| < band·f_i.

    ``peaks_hz`` are the frequencies of every mode that sway or pitch excites (the undamped peaks),
    ``top_mode_hz`` that of the N-th pendulum's mode (the default fmax lies a little above it).
    Below a peak above ``top_mode_hz`` (a mode the model leaves out) the band reaches 2·band down.
    """
    peaks = np.sort(np.asarray(peaks_hz, dtype=float))
    if fmax_hz is None:
        fmax_hz = default_fmax_hz(peaks, top_mode_hz)
    elif not 0 < fmax_hz <= MAX_FREQUENCY_HZ:
        raise InputError(
            f"The frequency of interest --fmax must be a positive number of at most "
            f"{MAX_FREQUENCY_HZ:g} Hz, not {fmax_hz!r}."
        )
    f = fmax_hz * np.sqrt(np.arange(1, count + 1) / count)
    # Below a mode the model leaves out the band is twice as wide: the model has no pole there, and
    # the frozen mass absorbs only that mode's quasi-static share.
    lower = np.where(peaks > top_mode_hz * (1 + 1e-9), 1 - 2 * band, 1 - band)
    bands = tuple(
        (float(p * low), float(p * (1 + band)))
        for p, low in zip(peaks, lower, strict=True)
        if p * low < fmax_hz
    )
    keep = np.ones(f.size, dtype=bool)
    for low, high in bands:
        keep &= (f <= low) | (f >= high)
    return FrequencyGrid(frequencies_hz=f[keep], fmax_hz=float(fmax_hz), excluded_bands_hz=bands)


def user_grid(frequencies_hz: npt.ArrayLike, peaks_hz: npt.ArrayLike = ()) -> FrequencyGrid:
    """A grid given by the user [Hz]; a frequency on an undamped peak is refused (the response is infinite)."""
    f = np.sort(np.asarray(frequencies_hz, dtype=float).ravel())
    if f.size == 0 or not (f[0] > 0 and f[-1] <= MAX_FREQUENCY_HZ):
        raise InputError(
            f"The fit frequencies must be positive numbers of at most {MAX_FREQUENCY_HZ:g} Hz, "
            f"not {f.tolist()!r}."
        )
    for p in np.asarray(peaks_hz, dtype=float):
        hit = np.abs(f - p) <= 1e-6 * p
        if hit.any():
            raise InputError(
                f"The fit frequency {f[hit][0]!r} Hz lies on the undamped peak at {p:.6g} Hz."
            )
    return FrequencyGrid(frequencies_hz=f, fmax_hz=float(f[-1]), automatic=False)
