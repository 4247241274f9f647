"""Full (two-sided) spectrum of an orbit from an orthogonal probe pair.

The pair is combined into ``z = x + i y`` (x horizontal, y vertical up; see
``docs/conventions.md``) and the complex DFT is taken. Positive frequencies are forward
whirl (``e^{+iωt}``, turning with the spin), negative ones backward whirl. With
``x = Re(X e^{iωt})`` and ``y = Re(Y e^{iωt})`` the two lines are

    forward  = |X + iY| / 2 ,    backward = |X* + iY*| / 2 ,

so a forward circle of radius r gives (r, 0) and an ellipse with semi-axes a, b gives
((a+b)/2, (a−b)/2) (Goldman & Muszynska 1999, "Application of full spectrum to rotating
machinery diagnostics", Orbit; Bently & Hatch 2002, "Fundamentals of rotating machinery
diagnostics"). Since z is complex no
factor 2 folds negative frequencies in: a line's amplitude is ``|Z_k| / sum(w)``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.fft
from numpy.typing import ArrayLike, NDArray

from rubsim.signal.windows import DetrendKind, WindowName, detrend_rows, enbw_hz, segments
from rubsim.signal.windows import window as make_window


@dataclass(frozen=True, eq=False)
class FullSpectrum:
    """Two-sided amplitude spectrum of ``z = x + iy``.

    Attributes
    ----------
    frequency_hz : ndarray
        Bin frequencies, Hz, ascending from −fs/2 to just below fs/2; > 0 forward whirl,
        < 0 backward whirl.
    amplitude : ndarray
        Radius of the circular orbit component at each bin, units of x and y.
    window : str
        Window name.
    resolution_hz, bin_spacing_hz, enbw_hz : float
        As in :class:`rubsim.signal.spectrum.Spectrum`, Hz.
    n_averages, segment_length : int
        Segments averaged and their length, samples.
    unit : str
        Unit label of ``amplitude``.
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

    def forward(self, f: float, tol: float | None = None) -> float:
        """Forward (+f) line amplitude: largest bin within ``tol`` Hz of f.

        Parameters
        ----------
        f : float
            Line frequency, Hz (its sign is ignored).
        tol : float, optional
            Search half-width, Hz (default the resolution 1/T).

        Returns
        -------
        float
            Radius of the forward circular component, units of the spectrum.
        """
        return self._line(abs(f), tol)

    def backward(self, f: float, tol: float | None = None) -> float:
        """Backward (−f) line amplitude: largest bin within ``tol`` Hz of −f.

        Parameters
        ----------
        f : float
            Line frequency, Hz (its sign is ignored).
        tol : float, optional
            Search half-width, Hz (default the resolution 1/T).

        Returns
        -------
        float
            Radius of the backward circular component, units of the spectrum.
        """
        return self._line(-abs(f), tol)

    def _line(self, f: float, tol: float | None) -> float:
        tol = self.resolution_hz if tol is None else tol
        inside = np.abs(self.frequency_hz - f) <= tol
        if not np.any(inside):
            raise ValueError(f"no bin within {tol} Hz of {f} Hz")
        return float(np.max(self.amplitude[inside]))


def full_spectrum(
    x: ArrayLike,
    y: ArrayLike,
    fs: float,
    window: WindowName = "hann",
    nfft: int | None = None,
    average: int | None = None,
    overlap: float = 0.5,
    detrend: DetrendKind = "mean",
    unit: str = "",
) -> FullSpectrum:
    """Full spectrum of an orbit from orthogonal probes x (horizontal) and y (vertical).

    Parameters
    ----------
    x, y : array_like, shape (n,)
        Horizontal and vertical displacements, same unit (e.g. m), same sampling.
    fs : float
        Sampling rate, Hz.
    window : {"hann", "flattop", "rect"}
        Window; ``"flattop"`` for amplitude accuracy off-bin.
    nfft : int, optional
        FFT length per segment, samples (zero-padding).
    average : int, optional
        Segment length, samples, for RMS averaging; ``None`` uses the whole record.
    overlap : float
        Segment overlap fraction.
    detrend : {"mean", "linear", None}
        Trend removed per segment (``"mean"`` removes the orbit centre).
    unit : str
        Label stored with the result.

    Returns
    -------
    FullSpectrum
        Forward (f > 0) and backward (f < 0) circular components, units of x.
    """
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    if x.shape != y.shape:
        raise ValueError("x and y must have the same shape")
    segs = detrend_rows(segments(x + 1j * y, average, overlap), detrend)
    length = segs.shape[1]
    nfft = length if nfft is None else int(nfft)
    if nfft < length:
        raise ValueError(f"nfft={nfft} is shorter than the segment ({length} samples)")
    w = make_window(window, length)
    Z = scipy.fft.fft(segs * w, n=nfft, axis=-1)
    amplitude = np.sqrt(np.mean(np.abs(Z) ** 2, axis=0)) / np.sum(w)
    return FullSpectrum(
        frequency_hz=np.fft.fftshift(np.fft.fftfreq(nfft, d=1.0 / fs)),
        amplitude=np.fft.fftshift(amplitude),
        window=window,
        resolution_hz=fs / length,
        bin_spacing_hz=fs / nfft,
        enbw_hz=enbw_hz(w, fs),
        n_averages=Z.shape[0],
        segment_length=length,
        unit=unit,
    )
