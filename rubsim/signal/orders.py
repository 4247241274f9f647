"""Shaft-order vectors (amplitude and phase of 0.5X, 1X, 2X, ...) by least squares.

Phase convention: an order-k component is ``A cos(k θ + φ)`` with θ the shaft angle, rad,
and the complex vector is ``C = A e^{iφ}`` so the component is ``Re(C e^{ikθ})``. For
:func:`harmonic_vectors` θ = 2π f t with t = 0 at the first sample; for :func:`order_track`
θ is the shaft angle passed in (θ = 0 mod 2π at the once-per-revolution mark). The "phase
lag" of Bently & Hatch (2002), used on polar/Bode plots, is ``-φ``.

The least-squares fit of sines at known frequencies is a block-wise tracking filter: over an integer number of periods of the lowest common
sub-harmonic the regressors are orthogonal and it equals the DFT at those orders
(Kay 1993, "Fundamentals of statistical signal processing I", ch. 4, linear model).
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction
from math import gcd, lcm

import numpy as np
from numpy.typing import ArrayLike, NDArray

from rubsim.signal.angle_domain import TWO_PI, resample_on_angle
from rubsim.units import hz_to_rpm

DEFAULT_ORDERS = (0.5, 1.0, 2.0, 3.0)


@dataclass(frozen=True, eq=False)
class HarmonicVectors:
    """Order vectors of a constant-speed record.

    Attributes
    ----------
    orders : ndarray
        Shaft orders fitted.
    vectors : ndarray of complex
        ``A e^{iφ}`` per order: peak amplitude (units of x) and phase (rad).
    dc : float
        Mean value, units of x.
    speed_hz : float
        Shaft speed used, Hz.
    n_samples : int
        Samples used (after trimming to whole periods).
    residual_rms : float
        RMS of what the fit does not explain, units of x.
    """

    orders: NDArray[np.float64]
    vectors: NDArray[np.complex128]
    dc: float
    speed_hz: float
    n_samples: int
    residual_rms: float

    @property
    def amplitude(self) -> NDArray[np.float64]:
        """Peak amplitude per order, units of x."""
        return np.abs(self.vectors)

    @property
    def phase_deg(self) -> NDArray[np.float64]:
        """Phase φ per order, deg, in (-180, 180]."""
        return np.degrees(np.angle(self.vectors))

    def vector(self, order: float) -> complex:
        """Complex vector of one fitted order.

        Parameters
        ----------
        order : float
            One of the fitted orders.

        Returns
        -------
        complex
            ``A e^{iφ}``, units of the record.
        """
        return complex(self.vectors[_index_of(self.orders, order)])

    def synthesise(self, t: ArrayLike, include_dc: bool = False) -> NDArray[np.float64]:
        """Sum of the fitted order components at times ``t``.

        Parameters
        ----------
        t : array_like
            Times, s, 0 at the first sample of the fit.
        include_dc : bool
            Add the fitted mean.

        Returns
        -------
        ndarray
            The synthesised record, units of the record.
        """
        theta = TWO_PI * self.speed_hz * np.asarray(t, dtype=float)
        phasors = np.exp(1j * np.outer(theta, self.orders))
        return (phasors @ self.vectors).real + (self.dc if include_dc else 0.0)


@dataclass(frozen=True, eq=False)
class OrderTrack:
    """Order vectors per block of whole revolutions (tracking filter output).

    Attributes
    ----------
    orders : ndarray
        Shaft orders tracked.
    vectors : ndarray of complex, shape (n_blocks, n_orders)
        ``A e^{iφ}`` per block and order, referenced to the shaft angle.
    dc : ndarray, shape (n_blocks,)
        Block mean, units of x.
    speed_rpm : ndarray, shape (n_blocks,)
        Mean speed over each block (revolutions / duration), rpm.
    time_s : ndarray, shape (n_blocks,)
        Time at the middle angle of each block, s.
    start_angle_rad : ndarray, shape (n_blocks,)
        Shaft angle at the start of each block, rad (a multiple of 2π).
    revs_per_block : int
        Revolutions per block.
    """

    orders: NDArray[np.float64]
    vectors: NDArray[np.complex128]
    dc: NDArray[np.float64]
    speed_rpm: NDArray[np.float64]
    time_s: NDArray[np.float64]
    start_angle_rad: NDArray[np.float64]
    revs_per_block: int

    @property
    def amplitude(self) -> NDArray[np.float64]:
        """Peak amplitude, shape (n_blocks, n_orders), units of x."""
        return np.abs(self.vectors)

    @property
    def phase_deg(self) -> NDArray[np.float64]:
        """Phase φ, deg, shape (n_blocks, n_orders)."""
        return np.degrees(np.angle(self.vectors))

    def order(self, order: float) -> NDArray[np.complex128]:
        """Complex vectors of one order over the blocks (for Bode / polar plots).

        Parameters
        ----------
        order : float
            One of the tracked orders.

        Returns
        -------
        ndarray of complex
            One vector per block, units of the record.
        """
        return self.vectors[:, _index_of(self.orders, order)]


def _index_of(orders: NDArray[np.float64], order: float) -> int:
    hits = np.flatnonzero(np.isclose(orders, order))
    if hits.size == 0:
        raise KeyError(f"order {order} was not fitted (have {orders.tolist()})")
    return int(hits[0])


def _check_orders(orders: ArrayLike) -> NDArray[np.float64]:
    k = np.atleast_1d(np.asarray(orders, dtype=float))
    if k.size == 0 or np.any(k <= 0.0) or np.unique(k).size != k.size:
        raise ValueError("orders must be distinct and > 0 (the mean is fitted separately)")
    return k


def fundamental_order(orders: ArrayLike, max_denominator: int = 16) -> float:
    """Largest order of which every order is an integer multiple (0.5 for 0.5, 1, 3).

    Parameters
    ----------
    orders : array_like
        Shaft orders (> 0).
    max_denominator : int
        Orders are read as fractions with denominators up to this.

    Returns
    -------
    float
        Fundamental order; its period is ``1 / fundamental`` revolutions.
    """
    fractions = [Fraction(float(k)).limit_denominator(max_denominator) for k in orders]
    num = 0
    den = 1
    for f in fractions:
        num = gcd(num, f.numerator)
        den = lcm(den, f.denominator)
    return num / den


#: Normal equations are solved when the Gram matrix is this well conditioned (relative error
#: ~ cond * 1e-16, below 1e-10); otherwise SVD least squares. Orders fitted over whole periods
#: are nearly orthogonal (cond ~ 1 to 10), and the normal equations are ~50x faster than SVD
#: on a 10 s record.
_GRAM_COND_LIMIT = 1e6


def _least_squares(design: np.ndarray, rhs: np.ndarray) -> np.ndarray:
    """``argmin |design @ c - rhs|`` per column of ``rhs``."""
    gram = design.T @ design
    if np.linalg.cond(gram) < _GRAM_COND_LIMIT:
        return np.linalg.solve(gram, design.T @ rhs)
    return np.linalg.lstsq(design, rhs, rcond=None)[0]


def fit_orders(
    rows: ArrayLike, angle: ArrayLike, orders: ArrayLike
) -> tuple[NDArray[np.float64], NDArray[np.complex128], NDArray[np.float64]]:
    """Least-squares fit of ``dc + Σ Re(C_k e^{i k θ})`` to each row.

    Parameters
    ----------
    rows : array_like, shape (n_rows, n) or (n,)
        Records sharing the same angle samples, any unit.
    angle : array_like, shape (n,)
        Shaft angle θ of each sample, rad.
    orders : array_like
        Orders k (> 0).

    Returns
    -------
    dc : ndarray, shape (n_rows,)
    vectors : ndarray of complex, shape (n_rows, n_orders)
    residual_rms : ndarray, shape (n_rows,)
        All in the unit of ``rows``.
    """
    rows = np.atleast_2d(np.asarray(rows, dtype=float))
    k = _check_orders(orders)
    phase = np.outer(np.asarray(angle, dtype=float), k)
    design = np.hstack([np.ones((phase.shape[0], 1)), np.cos(phase), np.sin(phase)])
    coef = _least_squares(design, rows.T)
    residual = rows - (design @ coef).T
    m = k.size
    vectors = (coef[1 : m + 1] - 1j * coef[m + 1 :]).T
    return coef[0], vectors, np.sqrt(np.mean(residual**2, axis=1))


def harmonic_vectors(
    x: ArrayLike,
    fs: float,
    speed_hz: float,
    orders: ArrayLike = DEFAULT_ORDERS,
    trim: bool = True,
) -> HarmonicVectors:
    """Amplitude and phase of shaft orders at constant speed, by least squares.

    Parameters
    ----------
    x : array_like, shape (n,)
        Record, any unit.
    fs : float
        Sampling rate, Hz.
    speed_hz : float
        Shaft speed, Hz (rev/s).
    orders : array_like
        Orders to fit (> 0), e.g. (0.5, 1, 2, 3).
    trim : bool
        Use only the longest leading part holding a whole number of periods of the
        fundamental sub-harmonic (:func:`fundamental_order`), when the record has one.

    Returns
    -------
    HarmonicVectors
        ``A e^{iφ}`` per order with ``x ≈ dc + Σ A cos(2π k f t + φ)``, t = 0 at x[0].
    """
    x = np.asarray(x, dtype=float)
    n = x.size
    if trim:
        samples_per_period = fs / (speed_hz * fundamental_order(orders))
        periods = int(np.floor(n / samples_per_period))
        n = round(periods * samples_per_period) if periods >= 1 else n
    theta = TWO_PI * speed_hz * np.arange(n) / fs
    dc, vectors, residual = fit_orders(x[:n], theta, orders)
    return HarmonicVectors(
        orders=_check_orders(orders),
        vectors=vectors[0],
        dc=float(dc[0]),
        speed_hz=float(speed_hz),
        n_samples=n,
        residual_rms=float(residual[0]),
    )


def order_track(
    x: ArrayLike,
    t: ArrayLike,
    shaft_angle: ArrayLike,
    orders: ArrayLike = (1.0, 2.0),
    revs_per_block: int = 4,
    samples_per_rev: int = 128,
) -> OrderTrack:
    """Order vectors per block of whole revolutions while the speed varies.

    The record is resampled on a uniform angle grid (:func:`resample_on_angle`) and cut into
    blocks of ``revs_per_block`` revolutions starting on a whole revolution; each block is
    fitted by :func:`fit_orders`. This is the tracking filter behind Bode and polar plots
    of a run-up or coast-down.

    Parameters
    ----------
    x : array_like, shape (n,)
        Record, any unit.
    t : array_like, shape (n,)
        Sample times, s.
    shaft_angle : array_like, shape (n,)
        Shaft angle, rad, strictly increasing.
    orders : array_like
        Orders to track (> 0). For half orders use an even ``revs_per_block``.
    revs_per_block : int
        Revolutions per block (trade speed resolution against noise rejection).
    samples_per_rev : int
        Angle samples per revolution.

    Returns
    -------
    OrderTrack
        Per block: mean speed (rpm), mid time (s), order vectors.
    """
    res = resample_on_angle(x, t, shaft_angle, samples_per_rev)
    per_block = revs_per_block * samples_per_rev
    n_blocks = (res.x.size - 1) // per_block
    if n_blocks < 1:
        raise ValueError(f"record holds fewer than {revs_per_block} whole revolutions")
    blocks = res.x[: n_blocks * per_block].reshape(n_blocks, per_block)
    local = res.angle_rad[:per_block] - res.angle_rad[0]
    dc, vectors, _ = fit_orders(blocks, local, orders)
    edges = np.arange(n_blocks + 1) * per_block
    start = res.angle_rad[edges[:-1]]
    vectors = vectors * np.exp(-1j * np.outer(start, _check_orders(orders)))
    duration = np.diff(res.time_s[edges])
    return OrderTrack(
        orders=_check_orders(orders),
        vectors=vectors,
        dc=dc,
        speed_rpm=hz_to_rpm(revs_per_block / duration),
        time_s=res.time_s[edges[:-1] + per_block // 2],
        start_angle_rad=start,
        revs_per_block=int(revs_per_block),
    )
