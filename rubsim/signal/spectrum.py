"""Amplitude spectrum of a real, uniformly sampled record (peak amplitude, units of x).

The DFT of a windowed block is scaled by the coherent gain ``sum(w)`` so that a sine of
amplitude A shows A (not A/2, not A/√2): ``A_k = 2 |X_k| / sum(w)`` for 0 < k < nfft/2 and
``|X_k| / sum(w)`` at DC and Nyquist (Heinzel, Rüdiger & Schilling 2002, linear spectrum
with S1 = sum(w)).
Averaging is RMS (power) averaging over overlapping segments (Welch 1967), so a stationary
sine keeps its amplitude while the noise floor settles. Band RMS uses the power scaling
``sum(w**2)`` (ibid., S2), so it is correct for lines and broadband content alike.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.fft
from numpy.typing import ArrayLike, NDArray

from rubsim.signal.windows import DetrendKind, WindowName, detrend_rows, enbw_hz, segments
from rubsim.signal.windows import window as make_window


@dataclass(frozen=True, eq=False)
class Spectrum:
    """One-sided amplitude spectrum.

    Attributes
    ----------
    frequency_hz : ndarray
        Bin frequencies, Hz, from 0 to fs/2.
    amplitude : ndarray
        Peak amplitude of a sine at each bin, units of the input (``unit``).
    window : str
        Window name.
    resolution_hz : float
        Analysis resolution 1/T of one segment, Hz (``fs / segment_length``).
    bin_spacing_hz : float
        Spacing of the frequency grid, Hz (``fs / nfft``; finer than ``resolution_hz``
        when zero-padded).
    enbw_hz : float
        Equivalent noise bandwidth of the window, Hz.
    n_averages : int
        Number of segments averaged.
    segment_length : int
        Samples per segment (before zero-padding).
    unit : str
        Unit label of ``amplitude`` (free text, e.g. ``"m"`` or ``"µrad"``).
    """

    frequency_hz: NDArray[np.float64]
    amplitude: NDArray[np.float64]
    window: str
    resolution_hz: float
    bin_spacing_hz: float
    enbw_hz: float
    n_averages: int
    segment_length: int
    unit: str = ""


@dataclass(frozen=True)
class Peak:
    """A spectral line.

    Attributes
    ----------
    frequency_hz : float
        Frequency of the line, Hz.
    amplitude : float
        Peak amplitude, units of the spectrum.
    """

    frequency_hz: float
    amplitude: float


def _windowed_rfft(
    x: ArrayLike,
    window: WindowName,
    nfft: int | None,
    average: int | None,
    overlap: float,
    detrend: DetrendKind,
    fast: bool = False,
) -> tuple[NDArray[np.complex128], NDArray[np.float64], int]:
    """Rows of rfft of the detrended, windowed segments; returns (X, w, nfft).

    ``fast`` (with ``nfft`` None) zero-pads each segment to the next length with small prime
    factors (``scipy.fft.next_fast_len``): a prime length such as 70,001 samples costs
    about 20 times as much.
    """
    x = np.asarray(x, dtype=float)
    segs = detrend_rows(segments(x, average, overlap), detrend)
    length = segs.shape[1]
    if nfft is None and fast:
        nfft = scipy.fft.next_fast_len(length, real=True)
    nfft = length if nfft is None else int(nfft)
    if nfft < length:
        raise ValueError(f"nfft={nfft} is shorter than the segment ({length} samples)")
    w = make_window(window, length)
    # scipy's FFT keeps its plans: 2x faster than numpy's for record lengths with large
    # prime factors (a whole number of revolutions rarely has small ones)
    return scipy.fft.rfft(segs * w, n=nfft, axis=-1), w, nfft


def _one_sided_factor(nfft: int) -> NDArray[np.float64]:
    """1 at DC (and Nyquist for even nfft), 2 elsewhere: folds negative frequencies."""
    factor = np.full(nfft // 2 + 1, 2.0)
    factor[0] = 1.0
    if nfft % 2 == 0:
        factor[-1] = 1.0
    return factor


def amplitude_spectrum(
    x: ArrayLike,
    fs: float,
    window: WindowName = "hann",
    nfft: int | None = None,
    average: int | None = None,
    overlap: float = 0.5,
    detrend: DetrendKind = "mean",
    unit: str = "",
) -> Spectrum:
    """Amplitude-correct (peak) spectrum of a real record.

    Parameters
    ----------
    x : array_like, shape (n,)
        Record, any unit (e.g. m for a proximity probe).
    fs : float
        Sampling rate, Hz.
    window : {"hann", "flattop", "rect"}
        ``"flattop"`` recovers any sine within 0.2 % (off-bin); ``"hann"`` is exact on-bin
        and up to 15 % low half-way between bins.
    nfft : int, optional
        FFT length per segment, samples; > segment length zero-pads (finer grid, same
        resolution).
    average : int, optional
        Segment length, samples, for RMS averaging; ``None`` analyses the whole record.
    overlap : float
        Segment overlap fraction when averaging.
    detrend : {"mean", "linear", None}
        Trend removed from each segment before windowing.
    unit : str
        Label stored with the result.

    Returns
    -------
    Spectrum
        Peak amplitude per bin, units of ``x``.
    """
    X, w, nfft = _windowed_rfft(x, window, nfft, average, overlap, detrend)
    scale = _one_sided_factor(nfft) / np.sum(w)
    amplitude = np.sqrt(np.mean(np.abs(X) ** 2, axis=0)) * scale
    return Spectrum(
        frequency_hz=np.fft.rfftfreq(nfft, d=1.0 / fs),
        amplitude=amplitude,
        window=window,
        resolution_hz=fs / w.size,
        bin_spacing_hz=fs / nfft,
        enbw_hz=enbw_hz(w, fs),
        n_averages=X.shape[0],
        segment_length=w.size,
        unit=unit,
    )


def peak_at(spectrum: Spectrum, f: float, tol: float | None = None) -> Peak:
    """Largest line of a spectrum within ``f ± tol``.

    Parameters
    ----------
    spectrum : Spectrum or FullSpectrum
        Any result with ``frequency_hz`` and ``amplitude`` (a full spectrum accepts f < 0
        for the reverse component).
    f : float
        Expected line frequency, Hz.
    tol : float, optional
        Search half-width, Hz; default ``spectrum.resolution_hz`` (a line's highest bin
        lies within half a resolution of its true frequency).

    Returns
    -------
    Peak
        Frequency (Hz) of the highest bin in the window and its amplitude.
    """
    tol = spectrum.resolution_hz if tol is None else tol
    inside = np.flatnonzero(np.abs(spectrum.frequency_hz - f) <= tol)
    if inside.size == 0:
        raise ValueError(f"no bin within {tol} Hz of {f} Hz")
    k = inside[np.argmax(spectrum.amplitude[inside])]
    return Peak(float(spectrum.frequency_hz[k]), float(spectrum.amplitude[k]))


def band_rms(
    x: ArrayLike,
    fs: float,
    f_lo: float,
    f_hi: float,
    window: WindowName = "hann",
    average: int | None = None,
    overlap: float = 0.5,
    derivative: int = 0,
) -> float:
    """RMS of a record in the band ``f_lo <= f <= f_hi``, optionally differentiated.

    Sums the power-scaled (``sum(w**2)``) one-sided spectrum over the band (Parseval); the
    mean of each segment is removed first, so DC never counts. Each segment is zero-padded
    to a fast FFT length (at most a few per cent longer): the band sum is then taken on a
    slightly finer frequency grid, with the scaling ``nfft · sum(w**2)`` that keeps Parseval
    exact, so the whole band is still the record's windowed RMS. The ``derivative``-th time derivative is taken in the frequency domain by weighting each bin
    with ``|jω|^(2·derivative)``; negative values integrate (``f_lo`` must then be > 0).

    Parameters
    ----------
    x : array_like, shape (n,)
        Record, any unit.
    fs : float
        Sampling rate, Hz.
    f_lo, f_hi : float
        Band edges, Hz (inclusive). A hann window leaks about ±2 bins, so keep edges at
        least that far from strong lines.
    window : {"hann", "flattop", "rect"}
        Window applied to each segment.
    average : int, optional
        Segment length, samples, for averaging; ``None`` uses the whole record.
    overlap : float
        Segment overlap fraction.
    derivative : int
        Order of time derivative (1: velocity from displacement, -2: displacement from
        acceleration).

    Returns
    -------
    float
        Band RMS, units of x per s**derivative.
    """
    if not 0.0 <= f_lo <= f_hi:
        raise ValueError("need 0 <= f_lo <= f_hi")
    if derivative < 0 and f_lo <= 0.0:
        raise ValueError("integration (derivative < 0) needs f_lo > 0")
    X, w, nfft = _windowed_rfft(x, window, None, average, overlap, "mean", fast=True)
    f = np.fft.rfftfreq(nfft, d=1.0 / fs)
    mean_square = _one_sided_factor(nfft) * np.mean(np.abs(X) ** 2, axis=0)
    mean_square /= nfft * np.sum(w**2)  # Parseval of the zero-padded DFT
    band = (f >= f_lo) & (f <= f_hi)
    weight = (2.0 * np.pi * f[band]) ** (2 * derivative)
    return float(np.sqrt(np.sum(mean_square[band] * weight)))
