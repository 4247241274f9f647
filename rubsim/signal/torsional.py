"""Torsional vibration as an encoder sees it: instantaneous speed and its ripple.

An encoder on the drive end reads the total angle ``Ω t + θz(t)``, with θz the torsional
(rz) rotation of that node, so its instantaneous speed is ``Ω + dθz/dt``
(Vance 1988, "Rotordynamics of turbomachinery", on torsional vibration).
Speeds are reported in rpm, torsional angles in µrad (docs/conventions.md, Units).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from rubsim.signal.spectrum import Spectrum, amplitude_spectrum
from rubsim.signal.windows import WindowName
from rubsim.units import RPM, URAD


@dataclass(frozen=True, eq=False)
class InstantaneousSpeed:
    """Encoder speed history and its ripple.

    Attributes
    ----------
    speed_rpm : ndarray, shape (n,)
        Instantaneous speed, rpm.
    mean_rpm : float
        Mean speed, rpm.
    ripple_pp_rpm : float
        Peak-to-peak of the fluctuation about the mean, rpm.
    ripple_rms_rpm : float
        RMS of the fluctuation about the mean, rpm.
    """

    speed_rpm: NDArray[np.float64]
    mean_rpm: float
    ripple_pp_rpm: float
    ripple_rms_rpm: float


def instantaneous_speed(
    theta_z_drive: ArrayLike, fs: float, nominal_speed: float
) -> InstantaneousSpeed:
    """Instantaneous speed ``Ω + dθz/dt`` seen by a drive-end encoder.

    Parameters
    ----------
    theta_z_drive : array_like, shape (n,)
        Torsional rotation of the drive-end node about +z, rad (superposed on Ω t).
    fs : float
        Sampling rate, Hz.
    nominal_speed : float
        Rigid-body spin speed Ω, rad/s.

    Returns
    -------
    InstantaneousSpeed
        Speed in rpm with its ripple. The derivative is the second-order central difference
        (one-sided at the ends), relative error ≈ (ω/fs)²/6 for a component at ω rad/s.
    """
    theta = np.asarray(theta_z_drive, dtype=float)
    omega = nominal_speed + np.gradient(theta, 1.0 / fs, edge_order=2)
    rpm = omega / RPM
    ripple = rpm - rpm.mean()
    return InstantaneousSpeed(
        speed_rpm=rpm,
        mean_rpm=float(rpm.mean()),
        ripple_pp_rpm=float(np.ptp(ripple)),
        ripple_rms_rpm=float(np.sqrt(np.mean(ripple**2))),
    )


def torsional_spectrum(
    theta_z: ArrayLike,
    fs: float,
    window: WindowName = "flattop",
    nfft: int | None = None,
    average: int | None = None,
) -> Spectrum:
    """Amplitude spectrum of a torsional angle in µrad (peak).

    Parameters
    ----------
    theta_z : array_like, shape (n,)
        Torsional rotation, rad.
    fs : float
        Sampling rate, Hz.
    window : {"hann", "flattop", "rect"}
        Window (flat-top by default: amplitudes within 0.2 % off-bin).
    nfft : int, optional
        FFT length (zero-padding), samples.
    average : int, optional
        Segment length, samples, for averaging.

    Returns
    -------
    Spectrum
        Peak torsional amplitude per bin, µrad.
    """
    spec = amplitude_spectrum(theta_z, fs, window, nfft=nfft, average=average)
    return dataclasses.replace(spec, amplitude=spec.amplitude / URAD, unit="µrad")
