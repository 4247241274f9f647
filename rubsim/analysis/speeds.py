"""The one rule for the spin speeds of the linear analyses (modal, Campbell, Bode)."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from rubsim.config import limits as lim
from rubsim.elements.bearings import ShortJournalBearing
from rubsim.model.rig import Rig


def needs_spin(rig: Rig) -> bool:
    """True when a bearing's coefficients exist only while the journal turns (an oil film)."""
    return any(isinstance(b.model, ShortJournalBearing) for b in rig.bearings)


def check_speeds(rig: Rig, speeds_rpm: ArrayLike, name: str = "--speed") -> np.ndarray:
    """Speeds in rpm, finite and plausible, 0 or at least ``MIN_SPIN_RPM``; > 0 when the rig
    has oil-film bearings.

    Parameters
    ----------
    rig : Rig
    speeds_rpm : array_like
        One speed or several, rpm.
    name : str
        The option the speeds came from, for the message.

    Returns
    -------
    numpy.ndarray
        The speeds, rpm (at least 1-D).

    Raises
    ------
    ValueError
        ``--speed: ...`` naming the offending speed.
    """
    rpm = np.atleast_1d(np.asarray(speeds_rpm, dtype=float))
    for v in rpm:
        lim.SPEED_RPM.check(float(v), name)
    if needs_spin(rig) and np.any(rpm <= 0):
        raise ValueError(
            f"{name}: {lim.fmt(float(rpm.min()))} rpm, but {rig.name} has oil-film bearings, "
            "whose coefficients need the journal to turn; give speeds > 0 rpm"
        )
    crawling = rpm[(rpm > 0) & (rpm < lim.MIN_SPIN_RPM)]
    if crawling.size:
        raise ValueError(
            f"{name}: {lim.fmt(float(crawling[0]))} rpm is neither at rest (0) nor turning "
            f"(at least {lim.fmt(lim.MIN_SPIN_RPM)} rpm)"
        )
    return rpm
