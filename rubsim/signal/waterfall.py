"""Waterfall (cascade) plots: amplitude spectra stacked over time or over speed.

Each row is an :func:`rubsim.signal.spectrum.amplitude_spectrum` of part of the record, so
rows are amplitude-correct (peak, units of x). Over time the record is cut into equal
segments; over speed each row gathers the samples whose speed falls in one bin, as a
run-up/coast-down cascade does (Bently & Hatch 2002; ISO 13373-2:2016).
"""

from __future__ import annotations

from dataclasses import dataclass
from itertools import pairwise

import numpy as np
from numpy.typing import ArrayLike, NDArray

from rubsim.signal.spectrum import amplitude_spectrum
from rubsim.signal.windows import WindowName, segment_step, segments


@dataclass(frozen=True, eq=False)
class Waterfall:
    """Spectra stacked along a second axis (time or speed).

    Attributes
    ----------
    amplitude : ndarray, shape (n_rows, n_frequencies)
        Peak amplitude, unit ``unit``; NaN rows for speed bins without data.
    frequency_hz : ndarray, shape (n_frequencies,)
        Frequency axis, Hz.
    row_values : ndarray, shape (n_rows,)
        Time of the segment centre (s) or mean speed in the bin (rpm).
    row_label : str
        ``"time"`` or ``"speed"``.
    row_unit : str
        ``"s"`` or ``"rpm"``.
    unit : str
        Unit of ``amplitude``.
    window : str
        Window name.
    segment_length : ndarray of int, shape (n_rows,)
        Samples analysed per row (0 for empty bins); resolution is fs / segment_length.
    """

    amplitude: NDArray[np.float64]
    frequency_hz: NDArray[np.float64]
    row_values: NDArray[np.float64]
    row_label: str
    row_unit: str
    unit: str
    window: str
    segment_length: NDArray[np.int_]

    def row_nearest(self, value: float) -> int:
        """Index of the row whose time (s) or speed (rpm) is closest to ``value``.

        Parameters
        ----------
        value : float
            Time, s, or speed, rpm (as the rows).

        Returns
        -------
        int
        """
        return int(np.nanargmin(np.abs(self.row_values - value)))


def waterfall_time(
    x: ArrayLike,
    fs: float,
    segment_s: float,
    overlap: float = 0.5,
    window: WindowName = "hann",
    fmax: float | None = None,
    unit: str = "",
) -> Waterfall:
    """Cascade of spectra over time (constant or slowly varying speed).

    Parameters
    ----------
    x : array_like, shape (n,)
        Record, any unit.
    fs : float
        Sampling rate, Hz.
    segment_s : float
        Segment length, s (resolution 1/segment_s Hz).
    overlap : float
        Overlap between segments, fraction.
    window : {"hann", "flattop", "rect"}
        Window per segment.
    fmax : float, optional
        Highest frequency kept, Hz.
    unit : str
        Unit label of x.

    Returns
    -------
    Waterfall
        Rows at the segment centre times, s (t = 0 at x[0]).
    """
    length = round(segment_s * fs)
    rows = segments(np.asarray(x, dtype=float), length, overlap)
    spectra = [amplitude_spectrum(r, fs, window) for r in rows]
    keep = _keep(spectra[0].frequency_hz, fmax)
    centres = (np.arange(len(rows)) * segment_step(length, overlap) + length / 2.0) / fs
    return Waterfall(
        amplitude=np.array([s.amplitude[keep] for s in spectra]),
        frequency_hz=spectra[0].frequency_hz[keep],
        row_values=centres,
        row_label="time",
        row_unit="s",
        unit=unit,
        window=window,
        segment_length=np.full(len(rows), length),
    )


def _keep(frequency_hz: NDArray[np.float64], fmax: float | None) -> NDArray[np.bool_]:
    return np.ones(frequency_hz.size, bool) if fmax is None else frequency_hz <= fmax


def _longest_run(mask: NDArray[np.bool_]) -> slice:
    """Slice of the longest run of True in ``mask`` (empty slice if none)."""
    padded = np.concatenate(([False], mask, [False])).astype(np.int8)
    change = np.flatnonzero(np.diff(padded))
    starts, stops = change[::2], change[1::2]
    if starts.size == 0:
        return slice(0, 0)
    j = int(np.argmax(stops - starts))
    return slice(int(starts[j]), int(stops[j]))


def _bin_runs(speed: NDArray[np.float64], edges: NDArray[np.float64], min_samples: int) -> list:
    """Per speed bin [lo, hi) (last bin closed), the longest contiguous run of samples."""
    runs = []
    for j, (lo, hi) in enumerate(pairwise(edges)):
        upper = speed <= hi if j == edges.size - 2 else speed < hi
        run = _longest_run((speed >= lo) & upper)
        runs.append(run if run.stop - run.start >= min_samples else slice(0, 0))
    return runs


def waterfall_speed(
    x: ArrayLike,
    fs: float,
    speed_rpm: ArrayLike,
    bins: int | ArrayLike = 20,
    window: WindowName = "hann",
    fmax: float | None = None,
    min_samples: int = 16,
    unit: str = "",
) -> Waterfall:
    """Cascade of spectra over speed for a run-up or coast-down.

    Parameters
    ----------
    x : array_like, shape (n,)
        Record, any unit.
    fs : float
        Sampling rate, Hz.
    speed_rpm : array_like, shape (n,)
        Shaft speed at each sample, rpm.
    bins : int or array_like
        Number of equal speed bins between the extreme speeds, or the bin edges, rpm.
    window : {"hann", "flattop", "rect"}
        Window per row.
    fmax : float, optional
        Highest frequency kept, Hz.
    min_samples : int
        Bins with fewer contiguous samples give a NaN row.
    unit : str
        Unit label of x.

    Returns
    -------
    Waterfall
        One row per bin, at the mean speed of the samples used (rpm). Each row analyses the
        longest contiguous run of samples in its bin, zero-padded to a common FFT length.
    """
    x = np.asarray(x, dtype=float)
    speed = np.asarray(speed_rpm, dtype=float)
    edges = np.linspace(speed.min(), speed.max(), bins + 1) if np.isscalar(bins) else bins
    runs = _bin_runs(speed, np.asarray(edges, dtype=float), min_samples)
    lengths = np.array([r.stop - r.start for r in runs])
    if lengths.max() == 0:
        raise ValueError(f"no speed bin holds {min_samples} contiguous samples")
    nfft = int(2 ** np.ceil(np.log2(lengths.max())))
    frequency = np.fft.rfftfreq(nfft, d=1.0 / fs)
    keep = _keep(frequency, fmax)
    amplitude = np.full((len(runs), int(keep.sum())), np.nan)
    values = np.full(len(runs), np.nan)
    for j, run in enumerate(runs):
        if lengths[j]:
            amplitude[j] = amplitude_spectrum(x[run], fs, window, nfft=nfft).amplitude[keep]
            values[j] = speed[run].mean()
    return Waterfall(amplitude, frequency[keep], values, "speed", "rpm", unit, window, lengths)
