"""Run a time simulation of a rig: map the rig and the options onto the Newmark integrator.

The rotor starts on its steady non-rubbing orbit plus the static deflection (the seed paper's
step 1) or at rest in static equilibrium; the housing starts at rest in its static
equilibrium. The static state is the rig's (or ``RunOptions.static_state``): the weight with
the static bearing reactions (``"film_equilibrium"``) or alone on the linearised films
(``"linearised"``, the paper's eq. 25), :func:`rubsim.analysis.static.static_load_vector`.
The seal centre is placed at the start speed in that same static state
(:func:`rubsim.analysis.static.seal_interference`), so the clearance is measured from it.
"""

from __future__ import annotations

import json
import time as wallclock
import warnings
from collections.abc import Callable
from dataclasses import replace

import numpy as np
import xarray as xr

from rubsim.analysis.static import seal_interference, static_deflection, static_load_vector
from rubsim.analysis.unbalance import unbalance_response
from rubsim.assembly import assemble
from rubsim.dofs import HOUSING_DOF
from rubsim.errors import InputError
from rubsim.integrate.advice import newmark_apparent_frequency, time_step_advice
from rubsim.integrate.newmark import NewmarkIntegrator, NewmarkResult, NewmarkState
from rubsim.integrate.specs import (
    ContactSpec,
    MotorSpec,
    SpeedProfile,
    Unbalance,
    rotor_polar_inertia,
)
from rubsim.model.rig import Rig
from rubsim.simulation.options import RPM, RunOptions
from rubsim.simulation.results import SimulationResult

#: Runs of more steps than this are done in chunks so that a progress bar can move.
_CHUNK_STEPS = 20_000
#: Modes checked for their resolution by the time step before a run.
_MODES_CHECKED = 40
#: A mode whose apparent frequency (average-acceleration Newmark) is off by more than this is
#: reported before the run: the spectra will show it shifted.
_PERIOD_ERROR_WARN = 0.02


def _with_overrides(rig: Rig, opts: RunOptions) -> Rig:
    if opts.static_state is not None:
        rig = rig.replace(static_state=opts.static_state)
    if rig.contact is None:
        return rig
    changes = {
        "clearance": opts.clearance,
        "stiffness": opts.contact_stiffness,
        "friction": opts.friction,
    }
    changes = {k: v for k, v in changes.items() if v is not None}
    return rig.replace(contact=replace(rig.contact, **changes)) if changes else rig


def contact_spec(rig: Rig, centre: tuple[float, float] = (0.0, 0.0)) -> ContactSpec:
    """The integrator's contact from the rig's contact and housing.

    ``centre`` is the seal centre with the housing at zero displacement, m
    (:attr:`rubsim.analysis.static.SealInterference.contact_origin` at the start speed).
    """
    c, dofs = rig.contact, rig.dofs
    housing = tuple(dofs.housing(d) for d in HOUSING_DOF) if rig.housing is not None else None
    offset = tuple(rig.housing.contact_offset) if rig.housing is not None else (0.0, 0.0, 0.0)
    return ContactSpec(
        kind=c.kind,
        rotor_dofs=(dofs.rotor(c.node, "x"), dofs.rotor(c.node, "y"), dofs.rotor(c.node, "rz")),
        clearance=c.clearance,
        stiffness=c.stiffness,
        damping=c.damping,
        friction=c.friction,
        rotor_radius=c.rotor_radius,
        housing_dofs=housing,
        direction=c.direction,
        arc=c.arc,
        offset=offset,
        regularisation_velocity=c.regularisation_velocity,
        centre=(float(centre[0]), float(centre[1])),
    )


def _seal_at_start(rig: Rig, opts: RunOptions):
    """The seal at static equilibrium at the start speed; warns when it touches at rest."""
    seal = seal_interference(rig, opts.start_speed)
    if opts.rub and seal.in_contact:
        warnings.warn(
            f"the seal interferes with the rotor's static position by "
            f"{seal.interference * 1e6:.4g} µm at {opts.start_speed / RPM:.6g} rpm "
            f"({seal.static_state}, seal centre from {seal.reference}): contact from t = 0 "
            f"with {seal.normal_force:.4g} N",
            stacklevel=3,
        )
    return seal


def drive_node(rig: Rig) -> int:
    """The node the motor drives: label ``drive`` or node 1."""
    return rig.labels.get("drive", 0)


def _motor(rig: Rig, opts: RunOptions, M) -> MotorSpec:
    dof = rig.dofs.rotor(drive_node(rig), "rz")
    if opts.motor == "pi":
        inertia = rotor_polar_inertia(M, rig.dofs.rotor_dofs("rz"))
        return MotorSpec.pi_from_bandwidth(dof, inertia, opts.motor_bandwidth_hz)
    return MotorSpec(kind=opts.motor, dof=dof)


def _stations(rig: Rig) -> dict[str, int]:
    stations = dict(sorted(rig.labels.items(), key=lambda kv: (kv[1], kv[0])))
    if rig.contact is not None and rig.contact.node not in stations.values():
        stations["contact"] = rig.contact.node
    return stations


def _initial(rig: Rig, opts: RunOptions) -> tuple[np.ndarray, np.ndarray]:
    speed = opts.start_speed
    static = static_deflection(rig, speed)
    if opts.initial == "rest" or not rig.unbalances:
        return static.displacement.copy(), np.zeros(rig.dofs.size)
    response = unbalance_response(rig, np.array([speed]))
    q, v = response.harmonic_state(0.0, static=static)
    if rig.housing is not None:  # the housing starts at rest (paper's step 1)
        idx = [rig.dofs.housing(d) for d in HOUSING_DOF]
        q[idx] = static.displacement[idx]
        v[idx] = 0.0
    return q, v


def _integrator(rig: Rig, opts: RunOptions, t_offset: float = 0.0,
                centre: tuple[float, float] = (0.0, 0.0)) -> NewmarkIntegrator:
    dofs = rig.dofs
    if opts.speed_rpm is not None:
        system = assemble(rig, opts.start_speed)
        matrices = (system.M, system.C, system.K)
        speed = opts.start_speed
    else:
        times, rpm = opts.profile
        speed = SpeedProfile(np.asarray(times, float) + t_offset, np.asarray(rpm, float) * RPM)
        system = assemble(rig, opts.start_speed)

        def matrices(w: float):
            s = assemble(rig, w)
            return s.M, s.C, s.K

    contacts = [contact_spec(rig, centre)] if (opts.rub and rig.contact is not None) else []
    if contacts:
        time_step_advice(system.M, system.K, contacts[0], opts.dt)
    warn_unresolved_modes(rig, opts.start_speed, opts.dt)
    unbalances = [
        Unbalance(dofs.rotor(u.node, "x"), dofs.rotor(u.node, "y"), u.me, u.phase)
        for u in rig.unbalances
    ]
    bound = 1.0  # a metre or a radian: far beyond any physical rotor vibration
    return NewmarkIntegrator(
        matrices,
        dt=opts.dt,
        speed=speed,
        f_static=static_load_vector(rig)[0],  # in rig.static_state, as _initial
        unbalances=unbalances,
        contacts=contacts,
        motor=_motor(rig, opts, system.M),
        scheme=opts.contact_scheme,
        divergence_bound=bound,
        dof_names=dofs.names(),
    )


def warn_unresolved_modes(rig: Rig, speed: float, dt: float) -> list[str]:
    """Warn about lateral and torsional modes below Nyquist that dt shifts by > 2 %.

    Average-acceleration Newmark shows a mode of frequency f at
    f' = atan(pi f dt) / (pi dt); the seed paper's 1180.63 Hz torsional mode appears near
    1130 Hz at dt = 1e-4 s.

    Returns
    -------
    list of str
        The warning messages (also issued with ``warnings.warn``).
    """
    from rubsim.analysis.modal import modal

    res = modal(rig, speed, n_modes=min(_MODES_CHECKED, rig.dofs.size // 2))
    messages = []
    for f, kind in zip(res.frequency_hz, res.kind):
        if kind not in ("lateral", "torsional") or not 0 < f < 0.5 / dt:
            continue
        seen = newmark_apparent_frequency(f, dt)
        if 1 - seen / f > _PERIOD_ERROR_WARN:
            messages.append(f"{kind} {f:.1f} Hz seen at {seen:.1f} Hz "
                            f"({100 * (seen / f - 1):+.1f} %)")
    if messages:
        torsional = [m for m in messages if m.startswith("torsional")]
        shown = torsional or messages[:1]
        warnings.warn(
            f"dt = {dt:g} s shifts {len(messages)} modes by more than "
            f"{100 * _PERIOD_ERROR_WARN:g} % (Newmark period error): " + "; ".join(shown),
            stacklevel=3,
        )
    return messages


def _probes(rig: Rig) -> tuple[dict[str, int], list[int]]:
    dofs = rig.dofs
    stations = _stations(rig)
    probes = []
    for node in stations.values():
        probes += [dofs.rotor(node, "x"), dofs.rotor(node, "y"), dofs.rotor(node, "rz")]
    if rig.housing is not None:
        probes += [dofs.housing(d) for d in HOUSING_DOF]
    probes.append(dofs.rotor(drive_node(rig), "rz"))
    return stations, probes


def _concatenate(parts: list[NewmarkResult]) -> dict[str, np.ndarray]:
    """Join chunked runs: each chunk's index 0 repeats the previous chunk's last state."""
    keys = ("time", "speed", "angle", "normal_force", "friction_force", "slide_velocity",
            "friction_energy", "in_contact", "motor_torque", "probe_time", "probe_x", "probe_v")
    out = {}
    for k in keys:
        arrays = [getattr(p, k) if i == 0 else getattr(p, k)[1:] for i, p in enumerate(parts)]
        out[k] = np.concatenate(arrays)
    return out


def _saved_state(rig: Rig, previous: SimulationResult, opts: RunOptions) -> NewmarkState:
    ds = previous.dataset
    if ds.attrs.get("rig") != rig.name or ds.sizes.get("dof") != rig.dofs.size:
        raise InputError(
            f"continue: the saved run is of rig {ds.attrs.get('rig')!r} with "
            f"{ds.sizes.get('dof')} DOF, not of {rig.name!r} with {rig.dofs.size}"
        )
    t0 = float(ds.attrs["final_time"])
    speed = opts.speed_rpm * RPM if opts.speed_rpm is not None else opts.start_speed
    return NewmarkState(
        x=ds["final_x"].values.copy(), v=ds["final_v"].values.copy(),
        a=ds["final_a"].values.copy(), time=t0, angle=float(ds.attrs["final_angle"]),
        speed=speed, integrator=float(ds.attrs["final_integrator"]),
    )


def simulate(
    rig: Rig,
    options: RunOptions,
    progress: Callable[[float], None] | None = None,
    continue_from: SimulationResult | None = None,
) -> SimulationResult:
    """Integrate the rig in time with the rub contact.

    Parameters
    ----------
    rig : Rig
    options : RunOptions
    progress : callable, optional
        Called with the fraction done (0..1) after every chunk of steps.
    continue_from : SimulationResult, optional
        Start from the final state of this earlier run of the same rig (its time, shaft angle
        and controller state); ``options.initial`` is then ignored. A speed profile's times
        are taken from the start of the new run.

    Returns
    -------
    SimulationResult

    Raises
    ------
    rubsim.integrate.newmark.SimulationDiverged
        With the time, step and DOF where the state blew up.
    ValueError
        For options that do not fit the rig.
    """
    if options.rub and rig.contact is None:
        raise InputError(f"rig {rig.name!r} has no [contact]; run with rub off (--no-rub)")
    rig = _with_overrides(rig, options)
    t_wall = wallclock.perf_counter()
    t_offset = float(continue_from.dataset.attrs["final_time"]) if continue_from else 0.0
    seal = _seal_at_start(rig, options) if rig.contact is not None else None
    centre = tuple(seal.contact_origin) if seal is not None else (0.0, 0.0)
    integrator = _integrator(rig, options, t_offset, centre)
    if continue_from is not None:
        state = _saved_state(rig, continue_from, options)
    else:
        x0, v0 = _initial(rig, options)
        state = integrator.initial_state(x0, v0)
    n_left, parts = options.n_steps, []
    probes = _probes(rig)[1]
    while n_left > 0:
        n = min(n_left, _CHUNK_STEPS)
        # keep chunks aligned with the recording stride
        n = n - n % options.record_every if n < n_left else n
        res = integrator.run(n, state, probes=probes, record_every=options.record_every)
        parts.append(res)
        state = res.final_state
        n_left -= n
        if progress is not None:
            progress(1.0 - n_left / options.n_steps)
    wall = wallclock.perf_counter() - t_wall
    counters = {
        "steps": int(sum(p.steps for p in parts)),
        "newton_iterations": int(sum(p.newton_iterations for p in parts)),
        "factorisations": int(sum(p.factorisations for p in parts)),
        "contact_events": int(sum(p.contact_events for p in parts)),
        "dof": int(rig.dofs.size),
        "wall_s": float(wall),
    }
    data = _build_dataset(rig, options, parts, counters)
    data.attrs.update(_seal_attrs(rig, seal))
    return SimulationResult(data)


def _seal_attrs(rig: Rig, seal) -> dict:
    """The static state and the seal placement at the start speed, for the results file."""
    out = {"static_state": rig.static_state}
    if seal is not None:
        out.update(
            seal_reference=seal.reference,
            seal_offset_m=[float(v) for v in rig.contact.offset],
            seal_centre_m=[float(v) for v in seal.seal_centre],
            seal_origin_m=[float(v) for v in seal.contact_origin],
            seal_static_interference_m=float(seal.interference),
        )
    return out


def _build_dataset(rig: Rig, opts: RunOptions, parts: list[NewmarkResult],
                   counters: dict) -> xr.Dataset:
    stations, _ = _probes(rig)
    d = _concatenate(parts)
    k = opts.record_every
    px, pv = d["probe_x"], d["probe_v"]
    ns = len(stations)
    rotor = px[:, : 3 * ns].reshape(-1, ns, 3)
    t = d["probe_time"]
    has_contact = d["normal_force"].shape[1] > 0
    per_step = lambda a: (a[::k, 0] if has_contact else np.zeros(len(t)))
    ds = xr.Dataset(
        {
            "rotor_displacement": (("station", "axis", "time"),
                                   np.transpose(rotor[:, :, :2], (1, 2, 0)), {"units": "m"}),
            "torsion": (("station", "time"), rotor[:, :, 2].T, {"units": "rad"}),
            "drive_speed": ("time", d["speed"][::k] + pv[:, -1], {"units": "rad/s"}),
            "nominal_speed": ("time", d["speed"][::k], {"units": "rad/s"}),
            "shaft_angle": ("time", d["angle"][::k], {"units": "rad"}),
            "normal_force": ("time", per_step(d["normal_force"]), {"units": "N"}),
            "friction_force": ("time", per_step(d["friction_force"]), {"units": "N"}),
            "slide_velocity": ("time", per_step(d["slide_velocity"]), {"units": "m/s"}),
            "in_contact": ("time", per_step(d["in_contact"]).astype(np.int8), {"units": "1"}),
            "motor_torque": ("time", d["motor_torque"][::k], {"units": "N m"}),
            "friction_energy": ("time", per_step(d["friction_energy"]), {"units": "J"}),
        },
        coords={"time": ("time", t, {"units": "s"}), "station": list(stations),
                "station_node": ("station", [n + 1 for n in stations.values()]),
                "axis": ["x", "y"]},
    )
    if rig.housing is not None:
        h = px[:, 3 * ns : 3 * ns + 6]
        ds["housing"] = (("housing_dof", "time"), h.T, {"units": "m (x, y, z), rad (rx, ry, rz)"})
        ds = ds.assign_coords(housing_dof=list(HOUSING_DOF))
        if rig.contact is not None:
            c = list(stations)[list(stations.values()).index(rig.contact.node)]
            rel = ds["rotor_displacement"].sel(station=c).values - h.T[:2]
            ds["relative_displacement"] = (("axis", "time"), rel, {"units": "m"})
    contact_station = ""
    if rig.contact is not None:
        contact_station = list(stations)[list(stations.values()).index(rig.contact.node)]
    final = parts[-1].final_state
    ds["final_x"] = ("dof", final.x, {"units": "m, rad"})
    ds["final_v"] = ("dof", final.v, {"units": "m/s, rad/s"})
    ds["final_a"] = ("dof", final.a, {"units": "m/s^2, rad/s^2"})
    ds.attrs.update(
        rig=rig.name,
        options=json.dumps(opts.to_dict()),
        counters=json.dumps(counters),
        contact_station=contact_station,
        clearance_m=rig.contact.clearance if rig.contact is not None else 0.0,
        contact_kind=rig.contact.kind if rig.contact is not None else "",
        contact_direction=rig.contact.direction if rig.contact is not None else 0.0,
        contact_arc=list(rig.contact.arc) if rig.contact is not None else [0.0, 0.0],
        final_time=final.time,
        final_angle=final.angle,
        final_integrator=final.integrator,
        axis_convention="x horizontal, y vertical up, spin about +z from +x towards +y",
        software="rubsim",
    )
    return ds
