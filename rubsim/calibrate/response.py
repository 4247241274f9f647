"""Time-domain response targets: what a measured rub run is compared with.

Each :class:`ResponseTarget` names one number measured on a rig running at a constant speed
with rub (and, for ``orbit_ratio``, the same rig without rub), computed from the settled part
of a :class:`rubsim.simulation.results.SimulationResult`:

``rms``
    Standard deviation (RMS about the mean) of one probe, SI units of the probe:
    ``housing.x`` (any housing DOF: x, y, z, rx, ry, rz; m or rad), ``torsion.<station>``
    (torsional angle at a labelled node, rad), ``rotor.<station>.x`` / ``.y`` (m),
    ``relative.x`` / ``.y`` (rotor at the seal minus the housing, m).
``contacts_per_arc``
    Mean number of contact events per rubbing arc (events closer than half a revolution are
    one arc; :func:`rubsim.signal.contact_stats.contact_statistics`); 0 without contact.
``force_ratio``
    Largest normal contact force over the static load of the more loaded bearing (the
    rigid-pin reactions of the rotor's weight,
    :func:`rubsim.analysis.static.reference_bearing_load`; the study uses the same).
``orbit_ratio``
    Peak-to-peak orbit size at a station with rub over without, the larger of the x and y
    peak-to-peak values of each run (probe: the station label).
``settling_time``
    Time (from the start of the run, s) after which the largest normal force of every
    complete revolution stays within ±10 % of its quasi-steady level: the study's rule,
    :func:`rubsim.study.findings.settling` (one rule for both); ``nan`` when it does not settle
    within the run or there is no contact.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

import numpy as np

from rubsim.calibrate.frequencies import CalibrationError
from rubsim.dofs import HOUSING_DOF
from rubsim.results import derived
from rubsim.results.derived import per_revolution_peaks
from rubsim.simulation.results import SimulationResult
from rubsim.study.findings import settling

__all__ = [
    "RESPONSE_KINDS",
    "ResponseTarget",
    "contacts_per_arc",
    "orbit_size",
    "peak_normal_force",
    "per_revolution_peaks",
    "probe_record",
    "probe_rms",
    "settling_time",
]

ResponseKind = Literal["rms", "contacts_per_arc", "force_ratio", "orbit_ratio",
                       "settling_time"]
RESPONSE_KINDS: tuple[str, ...] = ("rms", "contacts_per_arc", "force_ratio", "orbit_ratio",
                                   "settling_time")
_NEEDS_PROBE = {"rms", "orbit_ratio"}


@dataclass(frozen=True)
class ResponseTarget:
    """One measured response number the calibrated rig must reproduce.

    Parameters
    ----------
    kind : {"rms", "contacts_per_arc", "force_ratio", "orbit_ratio", "settling_time"}
        What is measured (see the module docstring).
    speed_rpm : float
        Constant running speed of the run, rpm (> 0).
    value : float
        Measured (or published) value, SI units of the kind (m or rad for ``rms``, s for
        ``settling_time``, dimensionless otherwise); > 0.
    probe : str
        ``rms``: ``housing.<dof>``, ``torsion.<station>``, ``rotor.<station>.<x|y>`` or
        ``relative.<x|y>``; ``orbit_ratio``: a station label; empty for the other kinds.
    weight : float
        Weight of the log-ratio ``ln(fitted / value)`` in the least-squares sum (>= 0).
    label : str
        Name for reports.
    """

    kind: ResponseKind
    speed_rpm: float
    value: float
    probe: str = ""
    weight: float = 1.0
    label: str = ""

    def __post_init__(self) -> None:
        if self.kind not in RESPONSE_KINDS:
            raise CalibrationError(
                f"response target kind must be one of {RESPONSE_KINDS}, got {self.kind!r}")
        if not (self.speed_rpm > 0.0 and math.isfinite(self.speed_rpm)):
            raise CalibrationError(f"{self.name}: speed_rpm must be > 0, got {self.speed_rpm!r}")
        if not (self.value > 0.0 and math.isfinite(self.value)):
            raise CalibrationError(f"{self.name}: value must be > 0, got {self.value!r}")
        if self.weight < 0.0:
            raise CalibrationError(f"{self.name}: weight must be >= 0, got {self.weight}")
        if (self.kind in _NEEDS_PROBE) != bool(self.probe):
            need = "needs a probe" if self.kind in _NEEDS_PROBE else "takes no probe"
            raise CalibrationError(f"{self.name}: a {self.kind!r} target {need}")
        if self.kind == "rms":
            _parse_probe(self.probe)

    @property
    def name(self) -> str:
        """The label, or e.g. ``rms housing.x @ 700 rpm``."""
        if self.label:
            return self.label
        probe = f" {self.probe}" if self.probe else ""
        return f"{self.kind}{probe} @ {self.speed_rpm:g} rpm"

    @property
    def needs_baseline(self) -> bool:
        """True when a run without rub at the same speed is needed too."""
        return self.kind == "orbit_ratio"


def _parse_probe(probe: str) -> tuple[str, ...]:
    parts = tuple(probe.split("."))
    ok = (
        (len(parts) == 2 and parts[0] == "housing" and parts[1] in HOUSING_DOF)
        or (len(parts) == 2 and parts[0] == "torsion" and parts[1] != "")
        or (len(parts) == 3 and parts[0] == "rotor" and parts[2] in ("x", "y"))
        or (len(parts) == 2 and parts[0] == "relative" and parts[1] in ("x", "y"))
    )
    if not ok:
        raise CalibrationError(
            f"probe {probe!r}: expected housing.<{'|'.join(HOUSING_DOF)}>, torsion.<station>, "
            "rotor.<station>.<x|y> or relative.<x|y>")
    return parts


def _station(result: SimulationResult, name: str, probe: str) -> str:
    if name not in result.all_stations:
        raise CalibrationError(
            f"probe {probe!r}: no station {name!r} in the run (stations: "
            f"{', '.join(result.all_stations)})")
    return name


def probe_record(result: SimulationResult, probe: str, settle: float) -> np.ndarray:
    """The settled record of one probe, SI (m or rad).

    Parameters
    ----------
    result : SimulationResult
    probe : str
        ``housing.<dof>``, ``torsion.<station>``, ``rotor.<station>.<x|y>``, ``relative.<x|y>``.
    settle : float
        Seconds skipped at the start.

    Returns
    -------
    numpy.ndarray
    """
    parts = _parse_probe(probe)
    ds = result.after(settle)
    if parts[0] in ("housing", "relative"):
        var = "housing" if parts[0] == "housing" else "relative_displacement"
        if var not in ds:
            raise CalibrationError(f"probe {probe!r}: the run has no housing")
        dim = "housing_dof" if parts[0] == "housing" else "axis"
        return ds[var].sel({dim: parts[1]}).values
    station = _station(result, parts[1], probe)
    if parts[0] == "torsion":
        return ds["torsion"].sel(station=station).values
    return ds["rotor_displacement"].sel(station=station, axis=parts[2]).values


def probe_rms(result: SimulationResult, probe: str, settle: float) -> float:
    """RMS about the mean of a probe's settled record, SI (see :func:`probe_record`).

    Parameters
    ----------
    result : SimulationResult
        The run.
    probe : str
        As :func:`probe_record`.
    settle : float
        Seconds skipped at the start.

    Returns
    -------
    float
    """
    return float(np.std(probe_record(result, probe, settle)))


def contacts_per_arc(result: SimulationResult, settle: float) -> float:
    """Mean contact events per rubbing arc of the settled record; 0 without contact.

    Parameters
    ----------
    result : SimulationResult
        The run.
    settle : float
        Seconds skipped at the start.

    Returns
    -------
    float
    """
    stats = derived.contact_stats(result, settle)
    return float(stats.contacts_per_arc) if stats.n_arcs else 0.0


def peak_normal_force(result: SimulationResult, settle: float) -> float:
    """Largest normal contact force of the settled record, N.

    Parameters
    ----------
    result : SimulationResult
        The run.
    settle : float
        Seconds skipped at the start.

    Returns
    -------
    float
    """
    return float(result.after(settle)["normal_force"].max())


def orbit_size(result: SimulationResult, station: str, settle: float) -> float:
    """Larger of the x and y peak-to-peak displacements at a station, m.

    Parameters
    ----------
    result : SimulationResult
        The run.
    station : str
        Station label.
    settle : float
        Seconds skipped at the start.

    Returns
    -------
    float
    """
    _station(result, station, station)
    ds = result.after(settle)["rotor_displacement"].sel(station=station)
    return float(max(np.ptp(ds.sel(axis=a).values) for a in ("x", "y")))


def settling_time(result: SimulationResult) -> float:
    """When the per-revolution peak force settles, s, by the study's rule.

    Parameters
    ----------
    result : SimulationResult
        The run.

    Returns
    -------
    float
        :func:`rubsim.study.findings.settling`'s time; ``nan`` when it does not settle
        within the run or there is no contact.
    """
    t = settling(result).time_s
    return math.nan if t is None else float(t)
