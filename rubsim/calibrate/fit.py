"""Calibrate rig-file parameters to measured responses of rub runs and natural frequencies.

:func:`calibrate_response` adjusts a few uncertain rig-file values (paths as in
:func:`rubsim.calibrate.set_path`, plus the mass/stiffness scale
:data:`rubsim.calibrate.MASS_STIFFNESS_SCALE`) until short constant-speed simulations of the
rig reproduce measured numbers (:class:`rubsim.calibrate.ResponseTarget`: probe RMS values,
contacts per rubbing arc, force ratio, orbit ratio with/without rub, settling time) and,
optionally, natural frequencies (:class:`rubsim.calibrate.Target`).

The objective is noisy and piecewise: a contact count jumps when one more bounce appears. The
search is therefore

1. on ``log(parameter)`` within bounds (every parameter positive, searched on a relative
   scale);
2. optionally a Latin-hypercube pre-scan of the box (``prescan`` points, McKay et al. 1979),
   whose best point (and the start) seeds
3. a bounded trust-region least-squares fit (:func:`scipy.optimize.least_squares`,
   ``method="trf"``) of the residuals ``w ln(fitted / measured)`` (responses) and
   ``w (f - f*) / f*`` (frequencies), with a forward-difference Jacobian whose step
   ``diff_step`` (in log-parameter) is large enough to step over the integrator's round-off
   and the contact's small discontinuities (default 3 %).

Every trial point is one rig-file table, validated by the schema and built as usual; all the
runs of a batch of points (the pre-scan, the Jacobian's columns) go to a process pool of at
most ``workers`` processes (never more than the cores available), forked after the numba
kernels were compiled once in the parent. ``budget`` bounds the number of parameter points
evaluated (each point costs one run per distinct speed, two where an orbit ratio needs the
run without rub); the best point seen is returned when it runs out.

References
----------
.. [1] M. D. McKay, R. J. Beckman, W. J. Conover, "A comparison of three methods for
   selecting values of input variables in the analysis of output from a computer code",
   Technometrics 21 (1979) 239-245 (Latin hypercube sampling).
.. [2] M. A. Branch, T. F. Coleman, Y. Li, SIAM J. Sci. Comput. 21 (1999) 1-23 (the
   trust-region reflective method of ``least_squares``).
"""

from __future__ import annotations

import math
import multiprocessing
import os
import time as wallclock
import warnings
from collections.abc import Sequence
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from scipy.optimize import least_squares
from scipy.stats import qmc

from rubsim.calibrate import response as resp
from rubsim.calibrate.frequencies import (
    CalibrationError,
    ParameterSpec,
    Target,
    _initial_values,
    achieved_frequencies,
    set_path,
)
from rubsim.calibrate.response import ResponseTarget
from rubsim.calibrate.scale import MASS_STIFFNESS_SCALE, scale_mass_stiffness
from rubsim.config.loader import RigFileError, build_rig, parse_rig
from rubsim.model.rig import Rig

__all__ = ["ResponseCalibration", "RunPlan", "calibrate_response", "evaluate_targets",
           "read_rig_table"]

from rubsim.units import RPM, si_to_micro  # RPM: one rpm in rad/s (rad_s = rpm * RPM)

#: Residual (in ln units, e^5 ~ 150x off) given to a target whose run diverged.
DIVERGED_PENALTY = 5.0
#: Fitted values below this fraction of the measured one count as this fraction in the
#: residual (ln 0 would be -inf: e.g. no contact at all gives 0 contacts per arc).
_FLOOR = 1e-3


@dataclass(frozen=True)
class RunPlan:
    """How the calibration's time simulations are run (one per speed, rub on/off).

    Parameters
    ----------
    duration : float
        Simulated time per run, s.
    dt : float
        Time step, s.
    settle : float
        Seconds skipped by the statistics (not by ``settling_time``, which uses the whole
        record).
    contact_scheme : {"implicit", "explicit"}
    motor : {"balance", "pi", "none"}
    """

    duration: float = 0.5
    dt: float = 1e-4
    settle: float = 0.2
    contact_scheme: str = "implicit"
    motor: str = "balance"

    def options(self, speed_rpm: float, rub: bool):
        """The :class:`rubsim.simulation.options.RunOptions` of one run.

        Parameters
        ----------
        speed_rpm : float
            Constant speed, rpm.
        rub : bool
            With the contact (False: the baseline).

        Returns
        -------
        RunOptions
        """
        from rubsim.simulation.options import RunOptions

        try:
            return RunOptions(duration=self.duration, speed_rpm=speed_rpm, dt=self.dt,
                              rub=rub, settle=self.settle, contact_scheme=self.contact_scheme,
                              motor=self.motor)
        except ValueError as err:
            raise CalibrationError(f"run plan: {err}") from None


def read_rig_table(source: str | Path) -> dict:
    """The raw table of a built-in rig (by name) or a rig file (by path), for calibration.

    Parameters
    ----------
    source : str or Path
        A built-in rig's name or a rig file.

    Returns
    -------
    dict
        The TOML table as read, before validation.

    Raises
    ------
    rubsim.config.loader.RigFileError
        If there is no such rig or the file is not valid TOML.
    """
    from rubsim.config.loader import _read

    return _read(source)[0]


# -- trial tables --------------------------------------------------------------------------------


def _apply(data: dict, parameters: Sequence[ParameterSpec], values: np.ndarray) -> dict:
    """The table with each parameter set; the mass/stiffness scale is applied last."""
    out, scale = data, 1.0
    for p, v in zip(parameters, values):
        if p.path == MASS_STIFFNESS_SCALE:
            scale = float(v)
        else:
            out = set_path(out, p.path, float(v))
    return scale_mass_stiffness(out, scale) if scale != 1.0 else out


def _start_values(data: dict, parameters: Sequence[ParameterSpec]) -> np.ndarray:
    """Start values: the rig file's for paths (as the frequency fit reads them), 1 for the
    mass/stiffness scale, each clipped into its bounds."""
    paths = [p for p in parameters if p.path != MASS_STIFFNESS_SCALE]
    read = iter(_initial_values(data, paths) if paths else [])
    return np.array([min(max(1.0, p.lower), p.upper) if p.path == MASS_STIFFNESS_SCALE
                     else next(read) for p in parameters])


def _build(table: dict, where: str = "calibration trial") -> Rig:
    try:
        return build_rig(parse_rig(table, where))
    except (RigFileError, ValueError, KeyError) as err:
        raise CalibrationError(f"{where} is invalid: {err}") from None


# -- runs and their measurements ----------------------------------------------------------------

# A run is (speed_rpm, rub); a measurement is (target index, what, probe).


def _runs_needed(targets: Sequence[ResponseTarget]) -> dict[tuple[float, bool], list]:
    runs: dict[tuple[float, bool], list] = {}
    for i, t in enumerate(targets):
        runs.setdefault((t.speed_rpm, True), []).append((i, t.kind, t.probe))
        if t.needs_baseline:
            runs.setdefault((t.speed_rpm, False), []).append((i, "orbit_size", t.probe))
    return runs


def _measure(result, what: str, probe: str, settle: float) -> float:
    if what == "rms":
        return resp.probe_rms(result, probe, settle)
    if what == "contacts_per_arc":
        return resp.contacts_per_arc(result, settle)
    if what == "force_ratio":
        return resp.peak_normal_force(result, settle)  # divided by the load in the parent
    if what in ("orbit_ratio", "orbit_size"):
        return resp.orbit_size(result, probe, settle)
    if what == "settling_time":
        return resp.settling_time(result)
    raise CalibrationError(f"unknown measurement {what!r}")


def _run_job(job: tuple) -> tuple[dict, list[str], str]:
    """Worker: one simulation of one trial table and its measurements."""
    from rubsim.integrate.newmark import SimulationDiverged
    from rubsim.simulation.run import simulate

    table, speed, rub, plan, wanted = job
    rig = _build(table)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            result = simulate(rig, plan.options(speed, rub))
        except SimulationDiverged as err:
            return {}, [], f"{speed:g} rpm {'rub' if rub else 'no rub'}: {err}"
    values = {(i, what): _measure(result, what, probe, plan.settle) for i, what, probe in wanted}
    return values, sorted({str(w.message) for w in caught}), ""


def _static_load(rig: Rig) -> float:
    from rubsim.analysis.static import reference_bearing_load

    return reference_bearing_load(rig)


@dataclass
class _Evaluator:
    """Evaluates batches of parameter points, in a pool, within a budget, with a cache."""

    data: dict
    parameters: tuple[ParameterSpec, ...]
    response: tuple[ResponseTarget, ...]
    frequency: tuple[Target, ...]
    frequency_speed: float
    plan: RunPlan
    budget: int
    pool: ProcessPoolExecutor | None
    cache: dict = field(default_factory=dict)
    simulations: int = 0
    warnings: set = field(default_factory=set)
    failures: list = field(default_factory=list)

    def achieved(self, points: Sequence[np.ndarray]) -> list[np.ndarray]:
        """Fitted value of every target (response targets first) at each log-point."""
        keys = [tuple(np.round(x, 12)) for x in points]
        todo = [k for k in dict.fromkeys(keys) if k not in self.cache]
        if len(self.cache) + len(todo) > self.budget:
            raise _BudgetExhausted
        tables = {k: _apply(self.data, self.parameters, np.exp(np.array(k))) for k in todo}
        rigs = {k: _build(t) for k, t in tables.items()}
        runs = _runs_needed(self.response)
        jobs = [(tables[k], s, rub, self.plan, wanted) for k in todo
                for (s, rub), wanted in runs.items()]
        mapper = self.pool.map if self.pool is not None else map
        outputs = list(mapper(_run_job, jobs))
        self.simulations += len(jobs)
        per_point = len(runs)
        for n, k in enumerate(todo):
            measured: dict = {}
            for values, warns, failure in outputs[n * per_point:(n + 1) * per_point]:
                measured.update(values)
                self.warnings.update(warns)
                if failure:
                    self.failures.append(failure)
            self.cache[k] = self._combine(rigs[k], measured)
        return [self.cache[k] for k in keys]

    def _combine(self, rig: Rig, measured: dict) -> np.ndarray:
        out = []
        load = _static_load(rig) if any(t.kind == "force_ratio" for t in self.response) else 1.0
        for i, t in enumerate(self.response):
            v = measured.get((i, t.kind), float("nan"))
            if t.kind == "force_ratio":
                v = v / load
            elif t.kind == "orbit_ratio":
                base = measured.get((i, "orbit_size"), float("nan"))
                v = v / base if base > 0 else float("nan")
            out.append(v)
        if self.frequency:
            out += list(achieved_frequencies(rig, self.frequency, self.frequency_speed))
        return np.array(out, dtype=float)

    def residuals(self, achieved: np.ndarray) -> np.ndarray:
        """Weighted residuals: ln ratios for responses, relative errors for frequencies."""
        r = []
        for t, a in zip(self.response, achieved):
            if t.kind == "settling_time" and math.isnan(a):
                a = self.plan.duration  # not settled: at least the whole run
            if math.isnan(a):
                r.append(t.weight * DIVERGED_PENALTY)
            else:
                r.append(t.weight * math.log(max(a, _FLOOR * t.value) / t.value))
        for t, a in zip(self.frequency, achieved[len(self.response):]):
            r.append(t.weight * (a - t.value_hz) / t.value_hz)
        return np.array(r)


class _BudgetExhausted(Exception):
    """The evaluation budget is used up."""


# -- the result -----------------------------------------------------------------------------------


def _display(t: ResponseTarget | Target, value: float) -> str:
    """A target value in the field's units (µm, µrad, s, Hz or dimensionless)."""
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return "not settled" if getattr(t, "kind", "") == "settling_time" else "n/a"
    if isinstance(t, Target):
        return f"{value:.4g} Hz"
    if t.kind == "rms":
        head = t.probe.split(".")[0]
        rotation = head == "torsion" or t.probe.split(".")[-1] in ("rx", "ry", "rz")
        return f"{si_to_micro(value):.4g} {'µrad' if rotation else 'µm'}"
    if t.kind == "settling_time":
        return f"{value:.3g} s"
    return f"{value:.4g}"


@dataclass(frozen=True, eq=False)
class ResponseCalibration:
    """Outcome of :func:`calibrate_response`.

    Attributes
    ----------
    parameters : tuple of ParameterSpec
    targets : tuple
        The response targets, then the frequency targets.
    initial, values : numpy.ndarray
        Start (clipped into the bounds) and fitted parameter values, SI (the scale is
        dimensionless).
    initial_achieved, achieved : numpy.ndarray
        Every target's value at the start and at the fit, SI / Hz (``nan``: not settled, or
        the run diverged).
    residuals : numpy.ndarray
        Weighted residuals at the fit.
    evaluations : int
        Parameter points evaluated (the budget counts these).
    simulations : int
        Time simulations run.
    wall_s : float
        Wall time, s.
    message : str
        How the search ended.
    plan : RunPlan
    data : dict
        The fitted rig-file table (validated).
    warnings : tuple of str
        Distinct warnings of the runs (time-step resolution and the like).
    failures : tuple of str
        Runs that diverged.
    """

    parameters: tuple[ParameterSpec, ...]
    targets: tuple
    initial: np.ndarray
    values: np.ndarray
    initial_achieved: np.ndarray
    achieved: np.ndarray
    residuals: np.ndarray
    evaluations: int
    simulations: int
    wall_s: float
    message: str
    plan: RunPlan
    data: dict = field(repr=False)
    warnings: tuple[str, ...] = ()
    failures: tuple[str, ...] = ()

    @property
    def fitted(self) -> dict[str, float]:
        """Fitted value of each parameter path."""
        return {p.path: float(v) for p, v in zip(self.parameters, self.values)}

    @property
    def ratios(self) -> np.ndarray:
        """Fitted over measured value of each target."""
        goal = np.array([_goal(t) for t in self.targets])
        return self.achieved / goal

    def at_bounds(self) -> list[str]:
        """Paths of the parameters that ended within 0.1 % of a bound."""
        return [p.path for p, v in zip(self.parameters, self.values)
                if v <= p.lower * 1.001 or v >= p.upper / 1.001]

    def rig(self) -> Rig:
        """The fitted rig."""
        return _build(self.data, "calibrated rig")

    def to_dict(self) -> dict:
        """JSON-ready summary (SI values)."""
        edge = set(self.at_bounds())
        return {
            "parameters": [{"path": p.path, "label": p.name, "initial": float(a),
                            "value": float(b), "lower": p.lower, "upper": p.upper,
                            "at_bound": p.path in edge}
                           for p, a, b in zip(self.parameters, self.initial, self.values)],
            "targets": [{"label": t.name, "measured": _goal(t), "initial": _num(a0),
                         "fitted": _num(a), "ratio": _num(a / _goal(t)), "weight": t.weight}
                        for t, a0, a in zip(self.targets, self.initial_achieved, self.achieved)],
            "evaluations": self.evaluations, "simulations": self.simulations,
            "wall_s": self.wall_s, "message": self.message,
            "warnings": list(self.warnings), "failures": list(self.failures),
        }

    def report_markdown(self) -> str:
        """The fit as Markdown: targets (measured, start, fitted, ratio, error), parameters."""
        p = self.plan
        lines = [
            f"Response calibration: {self.evaluations} parameter points, {self.simulations} "
            f"simulations ({p.duration:g} s each, dt {p.dt:g} s, statistics after "
            f"{p.settle:g} s, {p.contact_scheme} contact), {self.wall_s:.0f} s wall; "
            f"{self.message}.",
            "",
            "| target | measured | start | fitted | fitted / measured | error | weight |",
            "| --- | ---: | ---: | ---: | ---: | ---: | ---: |",
        ]
        for t, a0, a in zip(self.targets, self.initial_achieved, self.achieved):
            g = _goal(t)
            ratio = "–" if math.isnan(a) else f"{a / g:.3g}"
            err = "–" if math.isnan(a) else f"{100 * (a / g - 1):+.2f} %"
            lines.append(f"| {t.name} | {_display(t, g)} | {_display(t, a0)} | "
                         f"{_display(t, a)} | {ratio} | {err} | {t.weight:g} |")
        lines += ["", "| parameter | start | fitted | bounds | at bound |",
                  "| --- | ---: | ---: | --- | :---: |"]
        edge = set(self.at_bounds())
        for q, a, b in zip(self.parameters, self.initial, self.values):
            lines.append(f"| `{q.name}` | {a:.6g} | {b:.6g} | [{q.lower:.4g}, {q.upper:.4g}] | "
                         f"{'**yes**' if q.path in edge else 'no'} |")
        if self.failures:
            lines += ["", "Diverged runs:"] + [f"- {f}" for f in self.failures[:10]]
        return "\n".join(lines) + "\n"


def _goal(t: ResponseTarget | Target) -> float:
    return t.value_hz if isinstance(t, Target) else t.value


def _num(v: float) -> float | None:
    return None if math.isnan(v) else float(v)


# -- the calibration ------------------------------------------------------------------------------


def _check(rig: Rig, targets: Sequence[ResponseTarget]) -> None:
    stations = set(rig.labels) | {"contact"}
    for t in targets:
        names = []
        if t.kind == "orbit_ratio":
            names = [t.probe]
        elif t.kind == "rms" and t.probe.split(".")[0] in ("torsion", "rotor"):
            names = [t.probe.split(".")[1]]
        for n in names:
            if n not in stations:
                raise CalibrationError(f"{t.name}: no station {n!r} in the rig (labels: "
                                       f"{', '.join(sorted(rig.labels))})")
        if t.kind != "orbit_ratio" and rig.contact is None:
            raise CalibrationError(f"{t.name}: the rig has no [contact] to rub")
        if t.probe.split(".")[0] in ("housing", "relative") and rig.housing is None:
            raise CalibrationError(f"{t.name}: the rig has no [housing]")


def _cores() -> int:
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not on Linux
        return os.cpu_count() or 1


def evaluate_targets(rig_file_data: dict, targets: Sequence[ResponseTarget | Target],
                     plan: RunPlan | None = None, *, frequency_speed_rpm: float | None = None,
                     workers: int = 1) -> np.ndarray:
    """Every target's value for one rig-file table (no fitting), SI / Hz.

    Parameters
    ----------
    rig_file_data : dict
        Raw rig-file table.
    targets : sequence of ResponseTarget or Target
    plan : RunPlan, optional
    frequency_speed_rpm : float, optional
        Speed of the frequency targets' lateral and housing modes, rpm.
    workers : int
        Processes for the runs.

    Returns
    -------
    numpy.ndarray
        In the order response targets first, then frequency targets.
    """
    result = calibrate_response(rig_file_data, [], targets, plan,
                                frequency_speed_rpm=frequency_speed_rpm, budget=1,
                                workers=workers)
    return result.achieved


def calibrate_response(
    rig_file_data: dict,
    parameters: Sequence[ParameterSpec],
    targets: Sequence[ResponseTarget | Target],
    plan: RunPlan | None = None,
    *,
    frequency_speed_rpm: float | None = None,
    budget: int = 60,
    workers: int | None = None,
    prescan: int = 0,
    diff_step: float = 0.03,
    seed: int = 0,
    xtol: float = 1e-4,
    ftol: float = 1e-6,
) -> ResponseCalibration:
    """Fit rig-file parameters to measured responses of rub runs (and natural frequencies).

    Parameters
    ----------
    rig_file_data : dict
        The raw rig-file table (``tomllib.load`` of your rig file, or :func:`read_rig_table`);
        not modified.
    parameters : sequence of ParameterSpec
        What may change, with bounds (SI); a path may be :data:`MASS_STIFFNESS_SCALE`
        (start 1, applied after the other parameters). Empty: only evaluate the start.
    targets : sequence of ResponseTarget or Target
        Measured numbers; :class:`Target` are natural frequencies at
        ``frequency_speed_rpm``.
    plan : RunPlan, optional
        Duration, time step, settle time and contact scheme of the runs.
    frequency_speed_rpm : float, optional
        Spin speed of the frequency targets' lateral and housing modes, rpm (needed when
        any :class:`Target` is given).
    budget : int
        Largest number of parameter points evaluated (pre-scan included), >= 1.
    workers : int, optional
        Processes for the runs; default and upper limit: the cores available.
    prescan : int
        Latin-hypercube points over the log-bounds evaluated before the local fit (0: none).
    diff_step : float
        Forward-difference step of the Jacobian, in log-parameter (0.03: 3 %).
    seed : int
        Seed of the pre-scan.
    xtol, ftol : float
        Stopping tolerances of :func:`scipy.optimize.least_squares` (log-parameter, cost).

    Returns
    -------
    ResponseCalibration

    Raises
    ------
    CalibrationError
        Before any simulation, for a bad path, bound, target, probe, station or plan.
    """
    t_wall = wallclock.perf_counter()
    parameters = tuple(parameters)
    response = tuple(t for t in targets if isinstance(t, ResponseTarget))
    frequency = tuple(t for t in targets if isinstance(t, Target))
    if len(response) + len(frequency) != len(targets) or not targets:
        raise CalibrationError("targets must be ResponseTarget or Target objects (at least one)")
    paths = [p.path for p in parameters]
    if len(set(paths)) != len(paths):
        raise CalibrationError("each parameter path may appear only once")
    if frequency and not (frequency_speed_rpm and frequency_speed_rpm > 0):
        raise CalibrationError("frequency targets need frequency_speed_rpm > 0")
    if budget < 1:
        raise CalibrationError(f"budget must be >= 1 parameter point, got {budget}")
    if not 0.0 < diff_step < 1.0:
        raise CalibrationError(f"diff_step must be in (0, 1) (log-parameter), got {diff_step}")
    plan = plan or RunPlan()
    for t in response:
        plan.options(t.speed_rpm, True)  # validates the plan
    start = _start_values(rig_file_data, parameters)
    base_rig = _build(_apply(rig_file_data, parameters, start), "rig file to calibrate")
    _check(base_rig, response)
    lower = np.log([p.lower for p in parameters])
    upper = np.log([p.upper for p in parameters])
    x0 = np.log(start)

    n_workers = max(1, min(workers or _cores(), _cores()))
    pool = None
    if response and n_workers > 1:
        _warm_up(base_rig, plan, response[0].speed_rpm)
        pool = ProcessPoolExecutor(max_workers=n_workers,
                                   mp_context=multiprocessing.get_context("fork"))
    ev = _Evaluator(rig_file_data, parameters, response, frequency,
                    (frequency_speed_rpm or 0.0) * RPM, plan, budget, pool)
    best = {"x": x0, "cost": math.inf}

    def cost_of(x: np.ndarray, a: np.ndarray) -> float:
        c = 0.5 * float(np.sum(ev.residuals(a) ** 2))
        if c < best["cost"]:
            best.update(x=np.array(x), cost=c)
        return c

    message = "start evaluated"
    try:
        first = ev.achieved([x0])[0]
        cost_of(x0, first)
        if parameters and prescan > 0:
            sample = qmc.LatinHypercube(d=len(parameters), seed=seed).random(prescan)
            points = [lower + s * (upper - lower) for s in sample]
            for x, a in zip(points, ev.achieved(points)):
                cost_of(x, a)
            message = f"pre-scan of {prescan} points"
        if parameters:
            message = _local_fit(ev, best, cost_of, lower, upper, diff_step, xtol, ftol)
    except _BudgetExhausted:
        message = f"budget of {budget} parameter points used up; best point returned"
    finally:
        if pool is not None:
            pool.shutdown()
    x = best["x"]
    final = ev.cache[tuple(np.round(x, 12))]
    return ResponseCalibration(
        parameters=parameters, targets=response + frequency, initial=start, values=np.exp(x),
        initial_achieved=first, achieved=final, residuals=ev.residuals(final),
        evaluations=len(ev.cache), simulations=ev.simulations,
        wall_s=wallclock.perf_counter() - t_wall, message=message, plan=plan,
        data=_apply(rig_file_data, parameters, np.exp(x)), warnings=tuple(sorted(ev.warnings)),
        failures=tuple(ev.failures),
    )


def _local_fit(ev: _Evaluator, best: dict, cost_of, lower, upper, diff_step, xtol,
               ftol) -> str:
    """Bounded least squares from the best point so far, with a batched FD Jacobian."""

    def fun(x: np.ndarray) -> np.ndarray:
        a = ev.achieved([x])[0]
        cost_of(x, a)
        return ev.residuals(a)

    def jac(x: np.ndarray) -> np.ndarray:
        steps = np.where(x + diff_step <= upper, diff_step, -diff_step)
        points = [x + h * e for h, e in zip(steps, np.eye(x.size))]
        r0 = ev.residuals(ev.achieved([x])[0])
        cols = []
        for xp, a, h in zip(points, ev.achieved(points), steps):
            cost_of(xp, a)
            cols.append((ev.residuals(a) - r0) / h)
        return np.array(cols).T

    start = np.clip(best["x"], lower, upper)
    sol = least_squares(fun, start, jac=jac, bounds=(lower, upper), method="trf",
                        x_scale=1.0, xtol=xtol, ftol=ftol, gtol=1e-10,
                        max_nfev=ev.budget)
    return f"least squares: {sol.message}"


def _warm_up(rig: Rig, plan: RunPlan, speed_rpm: float) -> None:
    """Compile (or load) the numba kernels once in the parent before forking workers."""
    from rubsim.simulation.options import RunOptions
    from rubsim.simulation.run import simulate

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        simulate(rig, RunOptions(duration=20 * plan.dt, speed_rpm=speed_rpm, dt=plan.dt,
                                 contact_scheme=plan.contact_scheme, motor=plan.motor))
