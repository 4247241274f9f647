"""Is a natural frequency excited? The detector shared by the symptom table and the paper study.

A torsional or housing mode is excited when its free ringing shows between the running-speed
harmonics, or when its resonance lifts the forced harmonics near it (rules below).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from rubsim.results import derived
from rubsim.signal.spectrum import Spectrum

#: Levels below this fraction (-80 dB) of the largest line are window leakage and round-off,
#: not vibration (no probe resolves them): no floor is taken below it.
HIGH_FREQUENCY_FLOOR_FRACTION = 1e-4
#: A natural frequency (torsional or housing mode) is *excited* when either
#: (a) its free ringing shows: the spectrum *between* the running-speed harmonics peaks near
#: it at least MODE_EXCITED_FACTOR times (+20 dB) above the median inter-harmonic level
#: around it (a forced harmonic comb alone never does; a mode struck by irregular contacts
#: does), or
#: (b) its resonance lifts the forced harmonics: the largest harmonic n·1X near it is at
#: least HARMONIC_HUMP_FACTOR times (+14 dB) the median harmonic around it (a smooth comb is
#: within a factor 2 of its median over ±50 %; a mode damped 1 % lifts its nearest harmonic
#: by 10 to 50 times).
MODE_EXCITED_FACTOR = 10.0
HARMONIC_HUMP_FACTOR = 5.0
#: Bins within this many orders of a harmonic n·1X belong to that line (Hann main lobe and
#: leakage); only the middle half between two harmonics counts as inter-harmonic.
HARMONIC_GUARD_ORDERS = 0.25
#: The mode's peak is sought within ±3 % of its frequency (rig frequencies are calibrated to
#: 1 %, the damped hump is wider), and at least half a harmonic spacing either side, so that
#: a harmonic and inter-harmonic bins are always inside.
MODE_BAND = 0.03
#: The floors are medians from f / 1.5 to 1.5 f (the inter-harmonic one at least
#: HIGH_FREQUENCY_FLOOR_FRACTION of the spectrum's largest line: round-off is no floor).
MODE_FLOOR_SPAN = 1.5


# -- shared detectors (the symptom table and the paper study use these) ---------------------
@dataclass(frozen=True)
class ModeExcitation:
    """Whether a natural frequency is excited, read between and on the running-speed harmonics.

    Attributes
    ----------
    frequency_hz : float
        Where the mode was looked for (its Newmark-apparent frequency in a simulation), Hz.
    peak : float
        Largest amplitude within the mode band (inter-harmonic or harmonic), spectrum units.
    inter_peak_hz : float
        Frequency of the largest inter-harmonic bin in the band, Hz (NaN if none).
    inter_ratio : float
        That bin over the median inter-harmonic amplitude from f / ``MODE_FLOOR_SPAN`` to
        f · ``MODE_FLOOR_SPAN`` (NaN when undefined).
    hump_order : float
        Order of the largest harmonic in the band (NaN if none).
    hump_ratio : float
        That harmonic over the median harmonic amplitude in the same span (NaN when that
        median is round-off, below ``HIGH_FREQUENCY_FLOOR_FRACTION`` of the largest line).
    excited : bool
        ``inter_ratio >= MODE_EXCITED_FACTOR`` or ``hump_ratio >= HARMONIC_HUMP_FACTOR``.
    """

    frequency_hz: float
    peak: float
    inter_peak_hz: float
    inter_ratio: float
    hump_order: float
    hump_ratio: float
    excited: bool

    def describe(self) -> str:
        """The two comparisons in words, with their thresholds."""
        inter = (
            f"between harmonics {self.inter_ratio:.3g}× the inter-harmonic floor"
            if math.isfinite(self.inter_ratio)
            else "no inter-harmonic bins"
        )
        if math.isfinite(self.hump_ratio):
            hump = f"harmonic {self.hump_order:g}X {self.hump_ratio:.3g}× the median harmonic"
        elif math.isfinite(self.hump_order):
            hump = f"harmonic {self.hump_order:g}X over no comb above round-off (no hump)"
        else:
            hump = "no harmonic in the band"

        return (
            f"{self.frequency_hz:.1f} Hz: {inter} (≥ ×{MODE_EXCITED_FACTOR:g} excites), {hump} "
            f"(≥ ×{HARMONIC_HUMP_FACTOR:g} excites)"
        )


def inter_harmonic(frequency_hz: np.ndarray, speed_hz: float) -> np.ndarray:
    """Mask of bins farther than ``HARMONIC_GUARD_ORDERS`` from every harmonic n·1X (n ≥ 0).

    Parameters
    ----------
    frequency_hz : numpy.ndarray
        Bin frequencies, Hz.
    speed_hz : float
        Running speed, Hz.
    """
    orders = np.asarray(frequency_hz) / speed_hz
    return np.abs(orders - np.round(orders)) > HARMONIC_GUARD_ORDERS


def _harmonic_lines(spec: Spectrum, speed_hz: float, lo: float, hi: float):
    """(order, amplitude) of each harmonic n·1X in [lo, hi] Hz: the largest bin within ±1 bin."""
    ns = list(range(max(1, int(np.ceil(lo / speed_hz))), int(np.floor(hi / speed_hz)) + 1))
    amps = derived.line_amplitudes(spec, speed_hz, ns, search_bins=1) if ns else []
    return [(n, float(a)) for n, a in zip(ns, amps, strict=True) if math.isfinite(a)]


def mode_excitation(spec: Spectrum, frequency_hz: float, speed_hz: float) -> ModeExcitation:
    """Whether the mode at ``frequency_hz`` is excited.

    Free ringing between the harmonics, or a hump of the harmonics around it (see
    ``MODE_EXCITED_FACTOR``, ``HARMONIC_HUMP_FACTOR``).

    Parameters
    ----------
    spec : Spectrum
        Amplitude spectrum of the record (whole revolutions, Hann window).
    frequency_hz : float
        Natural frequency, Hz (at Newmark's apparent frequency for a simulated record).
    speed_hz : float
        Running speed, Hz.
    """
    f, a = spec.frequency_hz, spec.amplitude
    half = max(MODE_BAND * frequency_hz, 0.5 * speed_hz)
    lo, hi = frequency_hz / MODE_FLOOR_SPAN, frequency_hz * MODE_FLOOR_SPAN
    between = inter_harmonic(f, speed_hz)
    near = between & (np.abs(f - frequency_hz) <= half)
    around = between & (f >= lo) & (f <= hi)
    nan = math.nan
    inter_hz, inter_ratio, peak = nan, nan, nan
    if near.any() and around.any():
        i = np.flatnonzero(near)[np.argmax(a[near])]
        # round-off and leakage below -80 dB of the largest line are no vibration
        floor = max(float(np.median(a[around])), HIGH_FREQUENCY_FLOOR_FRACTION * a[1:].max())
        inter_hz, peak = float(f[i]), float(a[i])
        inter_ratio = peak / floor if floor > 0 else math.inf
    lines = _harmonic_lines(spec, speed_hz, lo, hi)
    close = [(n, v) for n, v in lines if abs(n * speed_hz - frequency_hz) <= half]
    hump_order, hump_ratio = nan, nan
    if close and len(lines) >= 3:
        hump_order, top = max(close, key=lambda nv: nv[1])
        # a hump is a resonance lifting a comb of forced harmonics: with the comb around it
        # at round-off (below -80 dB of the largest line, as for the inter-harmonic floor)
        # there is nothing lifted to compare with, and one clean line is no hump
        median = float(np.median([v for _, v in lines]))
        comb = median > HIGH_FREQUENCY_FLOOR_FRACTION * float(a[1:].max())
        hump_ratio = top / median if comb else nan
        peak = top if not math.isfinite(peak) else max(peak, top)
    excited = (math.isfinite(inter_ratio) and inter_ratio >= MODE_EXCITED_FACTOR) or (
        math.isfinite(hump_ratio) and hump_ratio >= HARMONIC_HUMP_FACTOR
    )
    return ModeExcitation(
        float(frequency_hz), peak, inter_hz, inter_ratio, float(hump_order), hump_ratio,
        bool(excited),
    )
