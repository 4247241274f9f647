"""The seed paper's study, end to end: linear analyses, six rub / no-rub runs, a report.

``run_paper_study(out_dir)`` reproduces the simulations of the MODAROT rig at 700, 1090 and
1500 rpm (dt = 1e-4 s, 10 s, average-acceleration Newmark, mu = 0.3), compares what the paper
publishes with rubsim's numbers and checks each qualitative finding. The six runs go to
worker processes (two on a 2-core machine).
"""

from __future__ import annotations

import json
import math
import multiprocessing
import time as wallclock
import warnings
from concurrent.futures import ProcessPoolExecutor
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np

from rubsim.study import findings as fnd
from rubsim.study import reference as ref

RPM = 2.0 * math.pi / 60.0
#: Modes computed to find the first three torsional ones among the lateral and housing modes.
TORSION_SEARCH_MODES = 60


@dataclass(frozen=True)
class StudyOptions:
    """How to run the study.

    Parameters
    ----------
    rig : str
        Built-in rig name or rig file.
    speeds_rpm : tuple of float
    duration : float
        Simulated time per run, s.
    dt : float
        Time step, s.
    settle : float
        Seconds skipped by the statistics (the paper's 1090 rpm case settles after ~3 s).
    workers : int
        Simulations run in parallel.
    contact_scheme : {"implicit", "explicit"}
        rubsim's implicit contact, or the paper's explicit one (force from the start of step).
    """

    rig: str = "modarot"
    speeds_rpm: tuple[float, ...] = ref.SPEEDS_RPM
    duration: float = ref.DURATION_S
    dt: float = ref.DT_S
    settle: float = 3.0
    workers: int = 2
    contact_scheme: str = "implicit"

    def __post_init__(self) -> None:
        from rubsim.config import limits as lim
        from rubsim.simulation.options import check_settle

        lim.DURATION.check(self.duration, "duration")
        lim.DT.check(self.dt, "dt")
        check_settle(self.settle, self.duration)
        for rpm in self.speeds_rpm:
            lim.SPEED_RPM.check(rpm, "speeds_rpm")
        if isinstance(self.workers, bool) or not isinstance(self.workers, int):
            raise ValueError(f"workers: expected a whole number, got {self.workers!r}")  # noqa: TRY004
        if self.workers < 1:
            raise ValueError("workers must be >= 1")
        if self.contact_scheme not in ("implicit", "explicit"):
            raise ValueError("contact_scheme must be 'implicit' or 'explicit'")


@dataclass
class StudyResult:
    """What the study found (plain data, written as ``study.json``)."""

    options: dict
    linear: dict
    comparison: list[dict] = field(default_factory=list)
    findings: list[dict] = field(default_factory=list)
    runs: dict = field(default_factory=dict)
    report: str = ""
    wall_s: float = 0.0


def _simulate_one(job: tuple) -> tuple[float, bool, str, dict]:
    """Worker: one simulation, saved to ``path``; returns its summary."""
    rig_name, speed, rub, duration, dt, settle, scheme, path = job
    from rubsim.config.loader import load_rig
    from rubsim.simulation.options import RunOptions
    from rubsim.simulation.run import simulate

    opts = RunOptions(duration=duration, speed_rpm=speed, dt=dt, rub=rub, settle=settle,
                      contact_scheme=scheme)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        result = simulate(load_rig(rig_name), opts)
    result.save(path)
    summary = result.summary(settle)
    summary["warnings"] = sorted({str(w.message) for w in caught})
    return speed, rub, path, summary


def _run_simulations(opts: StudyOptions, run_dir: Path, progress) -> dict:
    jobs = [
        (opts.rig, s, rub, opts.duration, opts.dt, opts.settle, opts.contact_scheme,
         str(run_dir / f"{'rub' if rub else 'norub'}_{s:g}rpm.nc"))
        for s in opts.speeds_rpm for rub in (True, False)
    ]
    out = {}
    if opts.workers == 1:
        results = map(_simulate_one, jobs)
        for k, r in enumerate(results, 1):
            out[(r[0], r[1])] = r
            progress(k / len(jobs))
        return out
    ctx = multiprocessing.get_context("fork")
    with ProcessPoolExecutor(max_workers=opts.workers, mp_context=ctx) as pool:
        for k, r in enumerate(pool.map(_simulate_one, jobs), 1):
            out[(r[0], r[1])] = r
            progress(k / len(jobs))
    return out


def linear_analyses(rig, speeds_rpm) -> dict:
    """Torsional and housing natural frequencies, the Bode peaks at the seal, criticals."""
    from rubsim.analysis.campbell import campbell
    from rubsim.analysis.modal import modal
    from rubsim.analysis.unbalance import unbalance_response

    m = modal(rig, speeds_rpm[0] * RPM, n_modes=TORSION_SEARCH_MODES)
    f = m.frequency_hz
    tors = [float(v) for v, k in zip(f, m.kind) if k == "torsional"][:3]
    housing = [float(v) for v, k in zip(f, m.kind) if k == "housing"]
    bode_rpm = np.linspace(300.0, 2000.0, 171)
    response = unbalance_response(rig, bode_rpm * RPM)
    peaks = response.peak_speeds("seal")
    camp = campbell(rig, np.linspace(300.0, 2000.0, 18) * RPM, n_modes=8)
    crit = [c for c in camp.critical_speeds() if c["kind"] == "lateral"]
    return {
        "torsional_hz": tors,
        "housing_hz": sorted(housing),
        "bode_peaks_rpm": peaks,
        "critical_speeds_rpm": crit,
        "_response": response,
        "_campbell": camp,
    }


def _housing_x_frequency(rig) -> float:
    h = rig.housing
    wn = math.sqrt(h.stiffness_diag[0] / h.mass_diag[0])
    zeta = h.damping_diag[0] / (2 * h.mass_diag[0] * wn)
    return wn * math.sqrt(1 - zeta**2) / (2 * math.pi)


def _comparison(speed, rub, base, settle, bearing_stations) -> dict:
    s_rub = rub.summary(settle)
    stats = fnd.contact_stats(rub, settle)
    row = {
        "speed_rpm": speed,
        "housing_rms_um": {"paper": ref.HOUSING_RMS_UM.get(speed),
                           "rubsim": s_rub["housing_rms_um"]["x"]},
        "torsional_rms_urad": {"paper": ref.TORSIONAL_RMS_URAD.get(speed),
                               "rubsim": s_rub["torsional_rms_urad"]},
        "contact_events_per_rev": stats.events_per_rev,
        "contacts_per_arc": stats.contacts_per_arc,
        "max_normal_force_n": s_rub["max_normal_force_n"],
        "orbit_ratio": {st: fnd.orbit_ratio(rub, base, st, settle) for st in bearing_stations},
    }
    return row


def _check_all(speed, rub, base, opts, linear, rig) -> list[fnd.Finding]:
    bearings = ["bearing1", "bearing2"]
    near_critical = abs(speed - ref.CRITICAL_RPM) < 0.05 * ref.CRITICAL_RPM
    # Off the critical the paper finds smaller / larger, distorted orbits with 2X, 3X; near it
    # the orbits are "enlarged ... but smooth": the resonance filters the harmonics.
    out = [] if near_critical else [
        fnd.check_orbit_change(rub, base, speed, ref.CRITICAL_RPM, opts.settle, bearings),
        fnd.check_new_harmonics(rub, base, speed, opts.settle),
    ]
    out += [
        fnd.check_high_frequency(rub, base, speed, opts.settle),
        fnd.check_torsional_modes(rub, speed, opts.settle, "seal", linear["torsional_hz"],
                                  opts.dt),
        fnd.check_housing_modes(rub, speed, opts.settle, _housing_x_frequency(rig)),
    ]
    if speed < ref.CRITICAL_RPM * 0.9:
        out.append(fnd.check_intermittent(rub, speed, opts.settle))
    if near_critical:
        out.append(fnd.check_continuous(rub, speed, opts.settle))
        out.append(fnd.check_settling(rub, speed))
    return out


def run_paper_study(out_dir: str | Path, options: StudyOptions | None = None,
                    progress=None) -> StudyResult:
    """Run the whole study and write ``report.md``, its figures and ``study.json``.

    Parameters
    ----------
    out_dir : str or pathlib.Path
        Report folder (created); the runs go to ``out_dir/runs``.
    options : StudyOptions, optional
    progress : callable, optional
        Called with (stage: str, fraction: float).

    Returns
    -------
    StudyResult
    """
    from rubsim.config.loader import load_rig
    from rubsim.simulation.results import SimulationResult
    from rubsim.study.paper_report import write_study_report

    opts = options or StudyOptions()
    progress = progress or (lambda stage, frac: None)
    t0 = wallclock.perf_counter()
    out_dir = Path(out_dir)
    run_dir = out_dir / "runs"
    run_dir.mkdir(parents=True, exist_ok=True)
    rig = load_rig(opts.rig)
    progress("linear analyses", 0.0)
    linear = linear_analyses(rig, opts.speeds_rpm)
    progress("simulations", 0.0)
    sims = _run_simulations(opts, run_dir, lambda f: progress("simulations", f))
    study = StudyResult(options=asdict(opts),
                        linear={k: v for k, v in linear.items() if not k.startswith("_")})
    pairs = {}
    for speed in opts.speeds_rpm:
        rub = SimulationResult.load(sims[(speed, True)][2])
        base = SimulationResult.load(sims[(speed, False)][2])
        pairs[speed] = (rub, base)
        study.comparison.append(_comparison(speed, rub, base, opts.settle,
                                            ["bearing1", "bearing2"]))
        study.findings += [asdict(f) for f in _check_all(speed, rub, base, opts, linear, rig)]
        study.runs[f"{speed:g}"] = {"rub": sims[(speed, True)][3],
                                   "no_rub": sims[(speed, False)][3]}
    progress("report", 0.0)
    study.wall_s = wallclock.perf_counter() - t0
    study.report = str(write_study_report(out_dir, study, pairs, linear, rig, opts))
    study.wall_s = wallclock.perf_counter() - t0
    (out_dir / "study.json").write_text(json.dumps(_jsonable(asdict(study)), indent=1))
    return study


def _jsonable(obj):
    from rubsim.cli_common import to_jsonable

    return to_jsonable(obj)
