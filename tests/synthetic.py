"""Synthetic SimulationResults for the report, plot, study and CLI tests (importable: tests/ is
on ``pythonpath``, see pyproject.toml and tests/conftest.py).

``make_result(rub=False)`` is a no-rub baseline: pure forward-elliptical 1X orbits, a still
housing, no torsion, constant speed. ``make_result(rub=True)`` is the seed paper's picture at
700 rpm: smaller orbits with 2X and 3X, a little broadband noise, an intermittent normal force
(three contacts per rubbing arc, once per revolution) ringing the housing at 25.41 / 43.01 Hz
and the shaft's first torsional mode at 132.48 Hz. The layout follows
rubsim/simulation/results.py exactly.
"""

from __future__ import annotations

import json

import numpy as np
import xarray as xr
from scipy.signal import fftconvolve

from rubsim.simulation.results import SimulationResult

FS = 3000.0  # Hz (Nyquist above the 1180.63 Hz torsional mode)
DURATION = 1.2  # s
SETTLE = 0.2  # s
SPEED_RPM = 700.0
STATIONS = ("bearing1", "seal", "bearing2")
SCALE = {"bearing1": 0.3, "seal": 1.0, "bearing2": 0.4}
AMPLITUDE_1X = 50e-6  # m at the seal, x
CLEARANCE = 45e-6  # m
RUB_ARC = 0.6  # rad either side of the contact direction (+x)
PEAK_FORCE = 60.0  # N
MU = 0.3
RADIUS = 0.025  # m
HOUSING_DOFS = ("x", "y", "z", "rx", "ry", "rz")


def _ring(force: np.ndarray, f_hz: float, zeta: float, peak: float) -> np.ndarray:
    """Response of a damped oscillator to ``force``, scaled to ``peak`` (same units)."""
    t = np.arange(force.size) / FS
    h = np.exp(-zeta * 2 * np.pi * f_hz * t) * np.sin(2 * np.pi * f_hz * t)
    out = fftconvolve(force, h)[: force.size]
    top = np.max(np.abs(out))
    return out * (peak / top) if top > 0 else out


def _contact_force(theta: np.ndarray) -> np.ndarray:
    """Three half-sine contacts per pass of the rubbing arc |θ mod 2π| < RUB_ARC."""
    phi = np.angle(np.exp(1j * theta))
    inside = np.abs(phi) < RUB_ARC
    lobes = np.sin(5 * np.pi * (phi + RUB_ARC) / (2 * RUB_ARC))
    return np.where(inside, PEAK_FORCE * np.clip(lobes, 0.0, None), 0.0)


def _orbits(theta: np.ndarray, rub: bool, rng: np.random.Generator, stations) -> np.ndarray:
    """rotor_displacement (station, axis, time), m."""
    a1 = AMPLITUDE_1X * (0.8 if rub else 1.0)
    out = np.empty((len(stations), 2, theta.size))
    for i, st in enumerate(stations):
        s = SCALE[st]
        x = a1 * s * np.cos(theta)
        y = 0.7 * a1 * s * np.sin(theta) - 10e-6 * s
        if rub:
            x += s * a1 * (0.15 * np.cos(2 * theta + 0.3) + 0.08 * np.cos(3 * theta - 0.5))
            y += s * a1 * (0.12 * np.sin(2 * theta) + 0.06 * np.sin(3 * theta + 0.2))
            x += 0.004 * a1 * rng.standard_normal(theta.size)
            y += 0.004 * a1 * rng.standard_normal(theta.size)
        out[i] = x, y
    return out


def make_result(
    rub: bool = True, ramp_rpm: float = 0.0, stations: tuple[str, ...] = STATIONS
) -> SimulationResult:
    """A small synthetic run (1.2 s at 3 kHz, 700 rpm) with or without rub.

    ``ramp_rpm`` adds a linear run-up by that many rpm over the record; ``stations`` is a
    subset of :data:`STATIONS` (it must hold "seal", the contact station).
    """
    rng = np.random.default_rng(7)
    t = np.arange(round(DURATION * FS)) / FS
    omega = (SPEED_RPM + ramp_rpm * t / DURATION) * 2 * np.pi / 60
    theta = np.concatenate(([0.0], np.cumsum(0.5 * (omega[1:] + omega[:-1]) / FS)))
    force = _contact_force(theta) if rub else np.zeros_like(t)
    rotor = _orbits(theta, rub, rng, stations)
    housing = np.zeros((6, t.size))
    housing[0] = _ring(force, 25.41, 0.02, 0.4e-6)
    housing[1] = _ring(MU * force, 43.01, 0.02, 0.15e-6)
    twist = _ring(MU * force * RADIUS, 132.48, 0.01, 3e-6)
    torsion = np.array(
        [twist * {"bearing1": 0.4, "seal": 1.0, "bearing2": 0.7}[st] for st in stations]
    )
    speed = omega + np.gradient(torsion[0], 1 / FS)
    ds = xr.Dataset(
        {
            "rotor_displacement": (("station", "axis", "time"), rotor, {"units": "m"}),
            "torsion": (("station", "time"), torsion, {"units": "rad"}),
            "relative_displacement": (
                ("axis", "time"),
                rotor[stations.index("seal")] - housing[:2],
                {"units": "m"},
            ),
            "housing": (("housing_dof", "time"), housing, {"units": "m, rad"}),
            "drive_speed": ("time", speed, {"units": "rad/s"}),
            "nominal_speed": ("time", omega, {"units": "rad/s"}),
            "shaft_angle": ("time", theta, {"units": "rad"}),
            "normal_force": ("time", force, {"units": "N"}),
            "friction_force": ("time", MU * force, {"units": "N"}),
            "in_contact": ("time", (force > 0).astype(np.int8), {"units": "1"}),
            "motor_torque": ("time", MU * force * RADIUS, {"units": "N m"}),
            "friction_energy": (
                "time",
                np.cumsum(MU * force * RADIUS * omega) / FS,
                {"units": "J"},
            ),
        },
        coords={
            "time": t,
            "station": list(stations),
            "axis": ["x", "y"],
            "housing_dof": list(HOUSING_DOFS),
        },
        attrs={
            "rig": "synthetic",
            "options": json.dumps({"speed_rpm": SPEED_RPM, "duration": DURATION, "settle": None}),
            "counters": json.dumps({"steps": t.size, "wall_s": 0.01, "dof": 120}),
            "contact_station": "seal",
            "clearance_m": CLEARANCE,
            "contact_kind": "point",  # not written by rubsim.simulation.run (yet)
            "contact_direction": 0.0,
        },
    )
    return SimulationResult(ds)
