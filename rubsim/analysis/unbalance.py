"""Steady-state synchronous (1X) response to unbalance.

Complex convention: a quantity at the spin speed Omega is ``x(t) = Re(X e^{i Omega t})``. An
unbalance ``me`` at angle ``phi`` (from +x towards +y at t = 0) turning with the rotor exerts
the force ``me Omega^2 (cos(Omega t + phi), sin(Omega t + phi))``. Since
``cos(Omega t + phi) = Re(e^{i phi} e^{i Omega t})`` and
``sin(Omega t + phi) = Re(-i e^{i phi} e^{i Omega t})``::

    F_x = me Omega^2 e^{i phi},    F_y = -i me Omega^2 e^{i phi},

and ``M q'' + C q' + K q = Re(F e^{i Omega t})`` has the steady solution ``Re(X e^{i Omega t})``
with ``(K(Omega) - Omega^2 M + i Omega C(Omega)) X = F`` (Friswell et al. 2010, §3.7 and
§6.2). One sparse LU (``splu``) is made per speed.

Phase convention: ``phase`` is the lag ``-arg(X)`` in degrees, in [0, 360): the angle the
rotor turns from t = 0 (the instant the unbalance of phase 0 points along +x, the keyphasor
reference) until the probe signal reaches its positive peak, since
``x(t) = |X| cos(Omega t - lag)``. For a Jeffcott rotor the x lag rises from 0 through 90 deg
at the critical speed towards 180 deg; the y probe, 90 deg further round in the spin
direction, lags 90 deg more.

References
----------
.. [1] M. I. Friswell et al., *Dynamics of Rotating Machines*, CUP 2010, §3.7 (unbalance
   response of the Jeffcott rotor), §6.2.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Literal

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from rubsim.analysis.static import StaticResult
from rubsim.assembly import assemble, rotating_force_vector
from rubsim.dofs import DofMap
from rubsim.model.rig import Rig, Unbalance
from rubsim.units import RPM, UM, peak_to_pk_pk, si_to_micro

if TYPE_CHECKING:
    import xarray as xr

_TRANSLATIONS = ("x", "y", "z")


def unbalance_force(rig: Rig, unbalances: Sequence[Unbalance]) -> np.ndarray:
    """Complex force amplitude per unit ``Omega^2``: ``F(Omega) = Omega^2 f``.

    Parameters
    ----------
    rig : Rig
    unbalances : sequence of Unbalance
        ``me`` in kg m, ``phase`` in rad.

    Returns
    -------
    numpy.ndarray, complex, shape (n_dof,)
        ``f_x = me e^{i phi}``, ``f_y = -i me e^{i phi}`` at each unbalance node, kg m.
    """
    return rotating_force_vector(unbalances, rig.dofs, 1.0)


def _unit(name: str) -> str:
    """Report unit of a DOF name: µm for translations, µrad for rotations (both 1e6 x SI)."""
    return "µm" if name.rsplit(" ", 1)[-1] in _TRANSLATIONS else "µrad"


def _refine_peak(speeds: np.ndarray, amp: np.ndarray, i: int) -> float:
    """Speed of a peak refined by a parabola through the three samples around it."""
    if i == 0 or i == speeds.size - 1:
        return float(speeds[i])
    c = np.polyfit(speeds[i - 1 : i + 2] - speeds[i], amp[i - 1 : i + 2], 2)
    if c[0] >= 0:
        return float(speeds[i])
    return float(speeds[i] - c[1] / (2 * c[0]))


@dataclass(frozen=True, eq=False)
class UnbalanceResponse:
    """Complex steady-state amplitudes against spin speed.

    Attributes
    ----------
    speeds : numpy.ndarray, shape (n_speeds,)
        Spin speeds, rad/s.
    response : numpy.ndarray, complex, shape (n_speeds, n_stored)
        ``X`` of the stored DOF, m (rad on rotations); ``x(t) = Re(X e^{i Omega t})``.
    dof_index : numpy.ndarray of int, shape (n_stored,)
        Global index of each stored column.
    dofs : DofMap
    unbalances : tuple of Unbalance
    """

    speeds: np.ndarray
    response: np.ndarray
    dof_index: np.ndarray
    dofs: DofMap
    unbalances: tuple[Unbalance, ...]

    @property
    def speeds_rpm(self) -> np.ndarray:
        """Spin speeds, rpm."""
        return self.speeds / RPM

    def complex_amplitude(self, node: int | str, direction: str = "x") -> np.ndarray:
        """``X`` of a rotor DOF against speed, m (rad for rx, ry, rz).

        Parameters
        ----------
        node : int or str
            0-based rotor node or a station label.
        direction : str
            ``"x"``, ``"y"``, ``"rx"``, ``"ry"`` or ``"rz"``.
        """
        g = self.dofs.rotor(node, direction)
        col = np.flatnonzero(self.dof_index == g)
        if col.size == 0:
            raise KeyError(f"{self.dofs.names()[g]} was not stored in this response")
        return self.response[:, col[0]]

    def amplitude(
        self, node: int | str, direction: str = "x", measure: Literal["0-pk", "pk-pk"] = "0-pk"
    ) -> np.ndarray:
        """Vibration amplitude against speed, µm (µrad for rotations).

        Parameters
        ----------
        node : int or str
        direction : str
            ``"x"`` (horizontal), ``"y"`` (vertical) or a rotation.
        measure : {"0-pk", "pk-pk"}
            Zero-to-peak ``|X|`` or peak-to-peak ``2 |X|``.
        """
        peak = np.abs(self.complex_amplitude(node, direction)) / UM  # µm or µrad
        return {"0-pk": peak, "pk-pk": peak_to_pk_pk(peak)}[measure]

    def phase(self, node: int | str, direction: str = "x") -> np.ndarray:
        """Phase lag ``-arg(X)`` in [0, 360) deg (module docstring: the convention).

        Parameters
        ----------
        node : int or str
            0-based rotor node or station label.
        direction : str
            ``"x"`` (horizontal), ``"y"`` (vertical) or a rotation.

        Returns
        -------
        numpy.ndarray
            One phase lag per speed, deg.
        """
        return np.mod(-np.degrees(np.angle(self.complex_amplitude(node, direction))), 360.0)

    def peak_speeds(self, node: int | str, prominence: float = 0.05) -> dict[str, list[float]]:
        """Critical speeds from the peaks of the horizontal and vertical amplitude.

        Anisotropic supports split a critical speed into a horizontal and a vertical one.

        Parameters
        ----------
        node : int or str
            0-based rotor node or station label.
        prominence : float
            Minimum peak prominence as a fraction of the largest amplitude (a maximum at
            either end of the speed range is not a peak).

        Returns
        -------
        dict
            ``{"horizontal": [rpm, ...], "vertical": [rpm, ...]}`` (parabola-refined).
        """
        from scipy.signal import find_peaks  # slow to import: only when asked

        out = {}
        for key, d in (("horizontal", "x"), ("vertical", "y")):
            amp = self.amplitude(node, d)
            peaks, _ = find_peaks(amp, prominence=prominence * amp.max())
            out[key] = [_refine_peak(self.speeds_rpm, amp, p) for p in peaks]
        return out

    def _speed_index(self, speed: float | None) -> int:
        if speed is None:
            if self.speeds.size != 1:
                raise ValueError("give the speed: this response has several speeds")
            return 0
        hit = np.flatnonzero(np.isclose(self.speeds, speed, rtol=1e-9, atol=1e-9))
        if hit.size == 0:
            raise ValueError(f"{speed} rad/s is not one of the computed speeds")
        return int(hit[0])

    def harmonic_state(
        self, t: float, speed: float | None = None, static: StaticResult | np.ndarray | None = None
    ) -> tuple[np.ndarray, np.ndarray]:
        """Displacement and velocity of the steady synchronous orbit at time ``t``.

        ``q = Re(X e^{i Omega t}) (+ q_static)``, ``q' = Re(i Omega X e^{i Omega t})``: the
        initial condition of a time integration that starts on the non-rubbing orbit.

        Parameters
        ----------
        t : float
            Time, s (the rotor angle is ``Omega t``; unbalance phases refer to t = 0).
        speed : float, optional
            One of the computed speeds, rad/s (needed when there are several).
        static : StaticResult or numpy.ndarray, optional
            Static deflection added to the displacement (m, rad).

        Returns
        -------
        q : numpy.ndarray, shape (n_dof,)
            Displacement, m (rad).
        v : numpy.ndarray, shape (n_dof,)
            Velocity, m/s (rad/s).
        """
        if self.dof_index.size != self.dofs.size:
            raise ValueError("harmonic_state needs a response stored at every DOF")
        i = self._speed_index(speed)
        omega = self.speeds[i]
        X = np.zeros(self.dofs.size, complex)
        X[self.dof_index] = self.response[i]
        e = X * np.exp(1j * omega * t)
        q, v = e.real.copy(), (1j * omega * e).real
        if static is not None:
            q += static.displacement if isinstance(static, StaticResult) else np.asarray(static)
        return q, v

    def _scaled(self) -> tuple[list[str], list[str], np.ndarray]:
        names = [self.dofs.names()[g] for g in self.dof_index]
        units = [_unit(n) for n in names]
        return names, units, si_to_micro(np.abs(self.response))

    @property
    def plot(self):
        """Figure shortcuts: ``response.plot(node)`` (Bode), ``response.plot.polar(node)``."""
        from rubsim.plots.accessors import ResponsePlots

        return ResponsePlots(self)

    def to_dict(self) -> dict:
        """JSON-ready data: speeds in rpm, amplitudes in µm (µrad) 0-pk, phase lag in deg."""
        names, units, amp = self._scaled()
        lag = np.mod(-np.degrees(np.angle(self.response)), 360.0)
        return {
            "convention": "x(t) = Re(X exp(i Omega t)); phase = lag -arg(X), deg",
            "speed_rpm": self.speeds_rpm.tolist(),
            "unbalances": [
                {"node": u.node + 1, "me_kg_m": u.me, "phase_deg": float(np.degrees(u.phase))}
                for u in self.unbalances
            ],
            "dofs": {
                n: {
                    "unit": u,
                    "amplitude_0pk": amp[:, k].tolist(),
                    "phase_lag_deg": lag[:, k].tolist(),
                }
                for k, (n, u) in enumerate(zip(names, units))
            },
        }

    def to_dataset(self) -> xr.Dataset:
        """The response as an :class:`xarray.Dataset` (dims ``speed``, ``dof``)."""
        import xarray as xr

        names, units, amp = self._scaled()
        data = {
            "amplitude_0pk": (("speed", "dof"), amp, {"units": "µm (µrad for rotations)"}),
            "phase_lag_deg": (("speed", "dof"), np.mod(-np.degrees(np.angle(self.response)), 360)),
            "X_re": (("speed", "dof"), self.response.real, {"units": "m or rad"}),
            "X_im": (("speed", "dof"), self.response.imag, {"units": "m or rad"}),
        }
        coords = {
            "speed_rpm": ("speed", self.speeds_rpm),
            "dof": names,
            "unit": ("dof", units),
            "dof_index": ("dof", self.dof_index),
        }
        attrs = {"convention": "x(t) = Re(X exp(i Omega t)); phase lag = -arg(X)"}
        return xr.Dataset(data, coords=coords, attrs=attrs)


def unbalance_response(
    rig: Rig,
    speeds: Sequence[float] | np.ndarray,
    unbalances: Sequence[Unbalance] | None = None,
    *,
    dofs: Sequence[int] | None = None,
    components: bool = True,
) -> UnbalanceResponse:
    """Steady-state response to rotating unbalance at each speed.

    The forces of the rig's components that turn with the shaft (``rotating_force``, e.g. a
    thermal bow among ``rig.parts``) act with the unbalances: ``F(Omega) = Omega^2 f +
    sum F_component(Omega)``.

    Parameters
    ----------
    rig : Rig
    speeds : array_like
        Spin speeds Omega, rad/s (0 gives a zero response).
    unbalances : sequence of Unbalance, optional
        ``me`` (kg m), ``phase`` (rad), ``node``; default the rig's own.
    dofs : sequence of int, optional
        Global DOF indices to store (ask ``rig.dofs``); default every DOF.
    components : bool
        Include the components' rotating forces (default); False: the unbalances alone.

    Returns
    -------
    UnbalanceResponse
    """
    speeds = np.asarray(speeds, dtype=float)
    unbalances = tuple(rig.unbalances if unbalances is None else unbalances)
    f = unbalance_force(rig, unbalances)
    index = np.arange(rig.dofs.size) if dofs is None else np.asarray(dofs, dtype=int)
    out = np.zeros((speeds.size, index.size), complex)
    parts = [c for c in rig.components() if hasattr(c, "rotating_force")] if components else []
    for i, omega in enumerate(speeds):
        force = omega**2 * f
        if parts:
            force = force + rotating_force_vector(parts, rig.dofs, float(omega))
        if omega == 0.0 or not force.any():
            continue
        s = assemble(rig, float(omega))
        dyn = sp.csc_matrix(s.K - omega**2 * s.M + 1j * omega * s.C)
        out[i] = spla.splu(dyn).solve(force)[index]
    return UnbalanceResponse(speeds, out, index, rig.dofs, unbalances)
