"""The results of a time simulation: an ``xarray.Dataset`` with named probes, saved whole.

Variables (SI units, stated in each variable's ``units`` attribute):

- ``rotor_displacement`` (station, axis, time): x and y of every labelled node, m;
- ``torsion`` (station, time): torsional angle of every labelled node about the nominal
  rotation, rad;
- ``relative_displacement`` (axis, time): rotor at the contact node minus the housing at the
  seal, m (present with a housing);
- ``housing`` (housing_dof, time): the housing's six DOF, m and rad;
- ``drive_speed`` (time): instantaneous speed at the drive end (what an encoder sees), rad/s;
- ``shaft_angle`` (time), rad; ``normal_force``, ``friction_force`` (time), N;
  ``in_contact`` (time), 0/1; ``motor_torque`` (time), N m; ``friction_energy`` (time), J.

Attributes hold the rig name, the run options (JSON) and the integrator's counters.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import xarray as xr

from rubsim.atomic import atomic_path
from rubsim.signal.contact_stats import contact_events


def save_dataset(ds: xr.Dataset, path: str | Path) -> Path:
    """Write a dataset to NetCDF atomically: a complete file or none at all.

    The data go to a temporary file in the target folder, which is renamed over the target
    only once it is completely written.
    """
    with atomic_path(path) as tmp:
        ds.to_netcdf(tmp, engine="scipy")
    return Path(path)


class SimulationResult:
    """A finished time simulation.

    Parameters
    ----------
    dataset : xarray.Dataset
        The probes (see the module docstring).
    """

    def __init__(self, dataset: xr.Dataset):
        self.dataset = dataset

    # -- persistence -------------------------------------------------------------------
    def save(self, path: str | Path) -> Path:
        """Save to NetCDF (written completely or not at all)."""
        return save_dataset(self.dataset, path)

    @classmethod
    def load(cls, path: str | Path) -> SimulationResult:
        """Read a result saved by :meth:`save`, checked first (see results_file.open_results).

        Raises
        ------
        rubsim.errors.ResultsFileError
            Missing, unreadable, not a rubsim run, or records too large for this machine.
        """
        from rubsim.simulation.results_file import open_results

        return cls(open_results(path))

    # -- convenience -------------------------------------------------------------------
    @property
    def time(self) -> np.ndarray:
        """Sample times, s."""
        return self.dataset["time"].values

    @property
    def options(self) -> dict:
        """The run options as saved."""
        return json.loads(self.dataset.attrs.get("options", "{}"))

    @property
    def counters(self) -> dict:
        """The integrator's counters (steps, Newton iterations, factorisations, ...)."""
        return json.loads(self.dataset.attrs.get("counters", "{}"))

    @property
    def all_stations(self) -> list[str]:
        """Every labelled station recorded (several labels may name one node)."""
        return [str(s) for s in self.dataset["station"].values]

    @property
    def stations(self) -> list[str]:
        """One station per recorded node (the first of its labels), for tables and figures."""
        names = self.all_stations
        if "station_node" not in self.dataset.coords:
            return names
        nodes = self.dataset["station_node"].values
        seen, out = set(), []
        for name, node in zip(names, nodes):
            if int(node) not in seen:
                seen.add(int(node))
                out.append(name)
        return out

    @property
    def sample_rate(self) -> float:
        """Sampling frequency of the records, Hz."""
        t = self.time
        return 1.0 / (t[1] - t[0])

    def after(self, settle: float) -> xr.Dataset:
        """The records from ``settle`` seconds on (statistics skip the start-up transient)."""
        t0 = float(self.time[0]) + settle
        if t0 >= float(self.time[-1]):
            raise ValueError(
                f"settle time {settle} s leaves no samples (the run covers "
                f"{self.time[0]:.3f}..{self.time[-1]:.3f} s)"
            )
        return self.dataset.sel(time=slice(t0, None))

    def summary(self, settle: float) -> dict:
        """The headline numbers of the run, in the field's units (µm, µrad, rpm, N).

        Parameters
        ----------
        settle : float
            Seconds skipped at the start before statistics are taken.
        """
        ds = self.after(settle)
        dt = float(self.time[1] - self.time[0])
        counters = self.counters
        contact = ds["in_contact"].values.astype(bool)
        starts = contact_events(contact.astype(float))[0].size
        out = {
            "steps": counters.get("steps"),
            "wall_s": counters.get("wall_s"),
            "dof": counters.get("dof"),
            "settle_s": settle,
            "contact_fraction": float(contact.mean()),
            "contact_events": starts,
            "max_normal_force_n": float(ds["normal_force"].max()),
            "orbit_pp_um": {
                st: {
                    ax: float(np.ptp(ds["rotor_displacement"].sel(station=st, axis=ax).values) * 1e6)
                    for ax in ("x", "y")
                }
                for st in self.all_stations
            },
        }
        if "housing" in ds:
            h = ds["housing"]
            out["housing_rms_um"] = {
                ax: float(np.std(h.sel(housing_dof=ax).values) * 1e6) for ax in ("x", "y")
            }
        contact_station = self.dataset.attrs.get("contact_station")
        if contact_station:
            tz = ds["torsion"].sel(station=contact_station).values
            out["torsional_rms_urad"] = float(np.std(tz) * 1e6)
        speed = ds["drive_speed"].values * 60 / (2 * np.pi)
        out["speed_mean_rpm"] = float(speed.mean())
        out["speed_ripple_rpm"] = float(np.ptp(speed))
        out["duration_s"] = float(self.time[-1] - self.time[0] + dt)
        return out
