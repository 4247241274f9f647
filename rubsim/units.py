"""The one definition of each unit conversion between rubsim's SI inside and the field's units.

rubsim computes in SI (m, rad, rad/s, s, N) and speaks to the user in rpm, µm, µrad and Hz
(docs/conventions.md, Units). Every conversion is defined here once; a constant is the size of
one field unit in SI, so ``value_si = value_field * UNIT`` and ``value_field = value_si / UNIT``::

    speed = 700 * RPM          # rad/s
    rpm = speed / RPM          # rpm
    x_um = x / UM              # µm

Amplitude conventions: a sine ``A sin(ωt)`` has peak (0-pk) amplitude ``A``, peak-to-peak
``2 A`` (:data:`PK_PK_PER_PEAK`) and RMS ``A / √2``. Spectra in rubsim give peak amplitudes;
"pk-pk" is said wherever a number is peak-to-peak.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

#: One revolution per minute, rad/s (2π / 60).
RPM = 2.0 * math.pi / 60.0
#: One micrometre, m.
UM = 1e-6
#: One microradian, rad.
URAD = 1e-6
#: One millimetre per second, m/s (velocity RMS of casing vibration).
MM_S = 1e-3
#: One meganewton per metre, N/m (contact stiffness on the command line).
MN_M = 1e6
#: Peak-to-peak over peak (0-pk) amplitude of a sine.
PK_PK_PER_PEAK = 2.0
#: Peak over RMS of a sine.
PEAK_PER_RMS = math.sqrt(2.0)
#: Seconds per minute: revolutions per second (Hz) to rpm.
SECONDS_PER_MINUTE = 60.0


def rpm_to_rad_s(rpm: ArrayLike) -> NDArray[np.float64] | float:
    """Speed in rpm to rad/s.

    Parameters
    ----------
    rpm : float or array_like
        Speed, rpm.

    Returns
    -------
    float or ndarray
        Speed, rad/s.
    """
    return _scaled(rpm, RPM)


def rad_s_to_rpm(speed: ArrayLike) -> NDArray[np.float64] | float:
    """Speed in rad/s to rpm.

    Parameters
    ----------
    speed : float or array_like
        Speed, rad/s.

    Returns
    -------
    float or ndarray
        Speed, rpm.
    """
    return _scaled(speed, 1.0 / RPM)


def hz_to_rpm(frequency_hz: ArrayLike) -> NDArray[np.float64] | float:
    """Revolutions per second (Hz) to rpm.

    Parameters
    ----------
    frequency_hz : float or array_like
        Speed, revolutions per second.

    Returns
    -------
    float or ndarray
        Speed, rpm.
    """
    return _scaled(frequency_hz, SECONDS_PER_MINUTE)


def rpm_to_hz(rpm: ArrayLike) -> NDArray[np.float64] | float:
    """Speed in rpm to revolutions per second (Hz): the frequency of 1X.

    Parameters
    ----------
    rpm : float or array_like
        Speed, rpm.

    Returns
    -------
    float or ndarray
        1X frequency, Hz.
    """
    return _scaled(rpm, 1.0 / SECONDS_PER_MINUTE)


def m_to_um(metres: ArrayLike) -> NDArray[np.float64] | float:
    """Length in m to µm.

    Parameters
    ----------
    metres : float or array_like
        Length or displacement, m.

    Returns
    -------
    float or ndarray
        The same in µm.
    """
    return _scaled(metres, 1.0 / UM)


def um_to_m(micrometres: ArrayLike) -> NDArray[np.float64] | float:
    """Length in µm to m.

    Parameters
    ----------
    micrometres : float or array_like
        Length or displacement, µm.

    Returns
    -------
    float or ndarray
        The same in m.
    """
    return _scaled(micrometres, UM)


def rad_to_urad(radians: ArrayLike) -> NDArray[np.float64] | float:
    """Angle in rad to µrad.

    Parameters
    ----------
    radians : float or array_like
        Angle, rad.

    Returns
    -------
    float or ndarray
        The same in µrad.
    """
    return _scaled(radians, 1.0 / URAD)


def si_to_micro(values: ArrayLike) -> NDArray[np.float64] | float:
    """A length (m) or an angle (rad) in µm or µrad: both are 1e6 times the SI value.

    Parameters
    ----------
    values : float or array_like
        Displacements in m or rotations in rad.

    Returns
    -------
    float or ndarray
        The same in µm or µrad.
    """
    return _scaled(values, 1.0 / UM)


def peak_to_pk_pk(peak: ArrayLike) -> NDArray[np.float64] | float:
    """Peak (0-pk) amplitude of a sine to its peak-to-peak value.

    Parameters
    ----------
    peak : float or array_like
        Peak amplitude, any unit.

    Returns
    -------
    float or ndarray
        Peak-to-peak, same unit.
    """
    return _scaled(peak, PK_PK_PER_PEAK)


def _scaled(value: ArrayLike, factor: float) -> NDArray[np.float64] | float:
    """``value * factor``: a float stays a float, anything else becomes a float array."""
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        return float(value) * factor
    return np.asarray(value, dtype=float) * factor
