"""Orbit metrics from an orthogonal probe pair at constant speed.

The 1X orbit ``x = Re(X e^{iθ})``, ``y = Re(Y e^{iθ})`` is an ellipse; written as
``z = x + iy = F e^{iθ} + B e^{-iθ}`` with forward ``F = (X + iY)/2`` and backward
``B = (X* + iY*)/2`` vectors, its semi-axes are ``|F| + |B|`` and ``||F| − |B||``, its major
axis lies at ``(arg F + arg B)/2`` from +x, and it whirls forward when ``|F| > |B|``
(Bently & Hatch 2002, "Fundamentals of rotating machinery diagnostics"; Muszynska 2005,
"Rotordynamics"). Axes: x horizontal, y vertical up (docs/conventions.md).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from rubsim.signal.keyphasor import keyphasor_indices
from rubsim.signal.orders import harmonic_vectors

__all__ = ["OrbitMetrics", "filter_orders", "keyphasor_indices", "orbit_metrics"]

DEFAULT_ORDERS = (0.5, 1.0, 2.0, 3.0)


@dataclass(frozen=True, eq=False)
class OrbitMetrics:
    """What an engineer reads off an orbit plot (units of x and y unless stated).

    Attributes
    ----------
    pp_raw_x, pp_raw_y : float
        Peak-to-peak of the raw (unfiltered) signals.
    pp_1x_x, pp_1x_y : float
        Peak-to-peak of the 1X-filtered signals (2 × 1X amplitude).
    vector_1x_x, vector_1x_y : complex
        1X vectors ``A e^{iφ}`` (phase convention of :mod:`rubsim.signal.orders`).
    forward_1x, backward_1x : float
        Radii of the forward and backward circular 1X components (full-spectrum lines).
    major_semi_axis, minor_semi_axis : float
        Semi-axes of the 1X ellipse.
    inclination_deg : float
        Angle of the major axis from +x towards +y, deg, in [0, 180).
    whirl : str
        ``"forward"``, ``"backward"`` or ``"line"`` (straight-line 1X orbit).
    centre : tuple of float
        Mean position (x, y).
    distortion_x, distortion_y, distortion : float
        RMS(raw − 1X − DC) / RMS(1X) per axis and for the orbit (|z|), dimensionless, over
        the whole periods of the fundamental sub-harmonic that the fit used.
    harmonic_ratio_x, harmonic_ratio_y : dict
        Order → amplitude / 1X amplitude per axis.
    harmonic_ratio_orbit : dict
        Order → orbit major semi-axis of that order / 1X major semi-axis.
    """

    pp_raw_x: float
    pp_raw_y: float
    pp_1x_x: float
    pp_1x_y: float
    vector_1x_x: complex
    vector_1x_y: complex
    forward_1x: float
    backward_1x: float
    major_semi_axis: float
    minor_semi_axis: float
    inclination_deg: float
    whirl: str
    centre: tuple[float, float]
    distortion_x: float
    distortion_y: float
    distortion: float
    harmonic_ratio_x: dict[float, float]
    harmonic_ratio_y: dict[float, float]
    harmonic_ratio_orbit: dict[float, float]


def filter_orders(
    x: ArrayLike, fs: float, speed_hz: float, orders: ArrayLike = (1.0,)
) -> NDArray[np.float64]:
    """The nX-filtered signal: the sum of the chosen order components, without DC.

    Parameters
    ----------
    x : array_like, shape (n,)
        Record, any unit.
    fs : float
        Sampling rate, Hz.
    speed_hz : float
        Constant shaft speed, Hz.
    orders : array_like
        Orders kept, e.g. (1,) for the 1X-filtered signal.

    Returns
    -------
    ndarray, shape (n,)
        Filtered record, units of x, at the input samples.
    """
    fit = harmonic_vectors(x, fs, speed_hz, orders)
    return fit.synthesise(np.arange(np.asarray(x).size) / fs)


def forward_backward(vector_x: complex, vector_y: complex) -> tuple[complex, complex]:
    """Forward and backward circular vectors of one order of an orbit.

    Parameters
    ----------
    vector_x, vector_y : complex
        Order vectors ``A e^{iφ}`` of the horizontal and vertical signals, any unit.

    Returns
    -------
    forward : complex
        ``F = (X + iY)/2``, with ``x + iy = F e^{ikθ} + B e^{-ikθ}``.
    backward : complex
        ``B = (X* + iY*)/2``.
    """
    cx, cy = complex(vector_x), complex(vector_y)
    return (cx + 1j * cy) / 2.0, (cx.conjugate() + 1j * cy.conjugate()) / 2.0


def _ellipse(vector_x: complex, vector_y: complex) -> tuple[float, float, float, float, float]:
    """(|F|, |B|, major, minor, inclination_deg) of the orbit of one order."""
    fwd, bwd = forward_backward(vector_x, vector_y)
    inclination = np.degrees(0.5 * (np.angle(fwd) + np.angle(bwd))) % 180.0
    return abs(fwd), abs(bwd), abs(fwd) + abs(bwd), abs(abs(fwd) - abs(bwd)), inclination


def _rms(a: NDArray) -> float:
    return float(np.sqrt(np.mean(np.abs(a) ** 2)))


def orbit_metrics(
    x: ArrayLike, y: ArrayLike, fs: float, speed_hz: float, orders: ArrayLike = DEFAULT_ORDERS
) -> OrbitMetrics:
    """Peak-to-peak, 1X ellipse, whirl direction, distortion and harmonic content of an orbit.

    Parameters
    ----------
    x, y : array_like, shape (n,)
        Horizontal and vertical displacement, same unit (e.g. m).
    fs : float
        Sampling rate, Hz.
    speed_hz : float
        Constant shaft speed, Hz.
    orders : array_like
        Orders fitted for the harmonic ratios; 1 is always included.

    Returns
    -------
    OrbitMetrics
    """
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    k = np.union1d(np.asarray(orders, dtype=float), [1.0])
    hx, hy = (harmonic_vectors(s, fs, speed_hz, k) for s in (x, y))
    cx, cy = hx.vector(1.0), hy.vector(1.0)
    fwd, bwd, major, minor, inclination = _ellipse(cx, cy)
    n = hx.n_samples  # whole periods of the fundamental sub-harmonic
    rotation = np.exp(2j * np.pi * speed_hz * np.arange(n) / fs)
    one_x = [(c * rotation).real for c in (cx, cy)]
    rest = [s[:n] - f - h.dc for s, f, h in zip((x, y), one_x, (hx, hy), strict=True)]
    ratio_orbit = {float(o): _ellipse(hx.vector(o), hy.vector(o))[2] / major for o in k}
    spread = max(fwd + bwd, np.finfo(float).tiny)
    whirl = "line" if abs(fwd - bwd) <= 1e-6 * spread else ("forward" if fwd > bwd else "backward")
    return OrbitMetrics(
        pp_raw_x=float(np.ptp(x)),
        pp_raw_y=float(np.ptp(y)),
        pp_1x_x=2.0 * abs(cx),
        pp_1x_y=2.0 * abs(cy),
        vector_1x_x=cx,
        vector_1x_y=cy,
        forward_1x=fwd,
        backward_1x=bwd,
        major_semi_axis=major,
        minor_semi_axis=minor,
        inclination_deg=float(inclination),
        whirl=whirl,
        centre=(hx.dc, hy.dc),
        distortion_x=_rms(rest[0]) / _rms(one_x[0]),
        distortion_y=_rms(rest[1]) / _rms(one_x[1]),
        distortion=_rms(rest[0] + 1j * rest[1]) / _rms(one_x[0] + 1j * one_x[1]),
        harmonic_ratio_x={float(o): abs(hx.vector(o)) / abs(cx) for o in k},
        harmonic_ratio_y={float(o): abs(hy.vector(o)) / abs(cy) for o in k},
        harmonic_ratio_orbit=ratio_orbit,
    )
