"""The ``rubsim`` command line: speeds in rpm, vibration in µm and µrad, frequencies in Hz.

Every command prints a one-line ``error: ...`` and exits with code 2 on bad input (set
``RUBSIM_DEBUG=1`` for the traceback); a diverging simulation exits with code 3.
"""

from __future__ import annotations

import os

# Small sparse eigen-problems run far slower with multi-threaded BLAS (ARPACK calls many tiny
# BLAS kernels); pin it before numpy loads unless the user chose otherwise.
for _var in ("OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "OMP_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import sys
import warnings
from pathlib import Path
from typing import Annotated

import typer

from rubsim.cli_common import RPM, UsageError, clean_errors, parse_speeds, print_json


def _one_line_warning(message, category, filename, lineno, line=None) -> str:
    return f"warning: {message}\n"


warnings.formatwarning = _one_line_warning

app = typer.Typer(
    add_completion=False,
    no_args_is_help=True,
    pretty_exceptions_show_locals=False,
    help="Rotor-to-stator rub simulation and diagnostics (speeds in rpm, vibration in µm).",
)

RigArg = Annotated[str, typer.Argument(help="Built-in rig name (see `rubsim rigs`) or a TOML path.")]
JsonOpt = Annotated[bool, typer.Option("--json", help="Print one JSON object on stdout.")]
PlotOpt = Annotated[Path | None, typer.Option("--plot", help="Write the figure (PNG, PDF, SVG).")]


def _console():
    from rich.console import Console

    return Console(stderr=False)


def _save_figure(fig, path: Path) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=120, bbox_inches="tight")


@app.command()
@clean_errors
def rigs() -> None:
    """List the built-in rigs."""
    from rich.table import Table

    from rubsim.config.loader import builtin_rigs

    table = Table("rig", "description")
    for name, text in builtin_rigs().items():
        table.add_row(name, text)
    _console().print(table)


@app.command()
@clean_errors
def modal(
    rig: RigArg,
    speed: Annotated[float, typer.Option("--speed", help="Spin speed, rpm.")] = 0.0,
    modes: Annotated[int, typer.Option("--modes", help="Number of modes.")] = 12,
    plot: Annotated[
        Path | None,
        typer.Option("--plot", help="Folder for one mode-shape figure per mode (PNG)."),
    ] = None,
    json_out: JsonOpt = False,
) -> None:
    """Damped natural frequencies, damping, whirl and kind of the lowest modes at one speed."""
    from rubsim.analysis.modal import modal as run_modal
    from rubsim.config.loader import load_rig

    if speed < 0:
        raise UsageError("--speed must be >= 0 rpm")
    if modes < 1:
        raise UsageError("--modes must be >= 1")
    the_rig = load_rig(rig)
    result = run_modal(the_rig, speed * RPM, n_modes=modes)
    data = result.to_dict()
    if plot is not None:
        from rubsim.plots.linear import plot_mode_shape

        for j, m in enumerate(data["modes"]):
            if m["kind"] in ("lateral", "torsional", "rigid"):
                name = f"mode_{j + 1:02d}_{m['kind']}_{m['frequency_hz']:.1f}Hz.png"
                _save_figure(plot_mode_shape(result, j, the_rig), plot / name)
    if json_out:
        keep = ("frequency_hz", "damping_ratio", "log_decrement", "kind", "whirl", "direction")
        print_json(
            {"speed_rpm": data["speed_rpm"],
             "modes": [{k: m[k] for k in keep} for m in data["modes"]]}
        )
        return
    from rich.table import Table

    table = Table("#", "f (Hz)", "ζ", "log dec", "kind", "whirl", "direction",
                  title=f"{rig} at {speed:g} rpm")
    for i, m in enumerate(data["modes"], 1):
        ld = m["log_decrement"]
        table.add_row(str(i), f"{m['frequency_hz']:.3f}", f"{m['damping_ratio']:.4f}",
                      "-" if ld is None else f"{ld:.3f}", m["kind"], m["whirl"] or "-",
                      m["direction"] or "-")
    _console().print(table)


@app.command()
@clean_errors
def campbell(
    rig: RigArg,
    speeds: Annotated[str, typer.Option("--speeds", help="START:STOP:N in rpm.")],
    modes: Annotated[int, typer.Option("--modes", help="Number of tracked modes.")] = 12,
    plot: PlotOpt = None,
    json_out: JsonOpt = False,
) -> None:
    """Campbell diagram with tracked modes and the critical speeds (1X crossings)."""
    from rubsim.analysis.campbell import campbell as run_campbell
    from rubsim.config.loader import load_rig

    rpm = parse_speeds(speeds)
    if modes < 1:
        raise UsageError("--modes must be >= 1")
    result = run_campbell(load_rig(rig), rpm * RPM, n_modes=modes)
    crit = result.critical_speeds()
    if plot is not None:
        from rubsim.plots.linear import plot_campbell

        _save_figure(plot_campbell(result), plot)
    if json_out:
        data = result.to_dict()
        data["critical_speeds_rpm"] = [
            {"rpm": c["rpm"], "kind": c["kind"], "whirl": c["whirl"],
             "direction": c.get("direction")}
            for c in crit
        ]
        print_json(data)
        return
    from rich.table import Table

    table = Table("rpm", "f (Hz)", "kind", "whirl", "direction", title=f"{rig}: critical speeds")
    for c in crit:
        table.add_row(f"{c['rpm']:.1f}", f"{c['frequency_hz']:.3f}", c["kind"],
                      c["whirl"] or "-", c.get("direction") or "-")
    _console().print(table)


@app.command()
@clean_errors
def bode(
    rig: RigArg,
    node: Annotated[str, typer.Option("--node", help="Station label or node number (1-based).")],
    speeds: Annotated[str, typer.Option("--speeds", help="START:STOP:N in rpm.")],
    plot: PlotOpt = None,
    json_out: JsonOpt = False,
) -> None:
    """Unbalance response (Bode) at a station, horizontal and vertical."""
    import numpy as np

    from rubsim.analysis.unbalance import unbalance_response
    from rubsim.config.loader import load_rig

    the_rig = load_rig(rig)
    rpm = parse_speeds(speeds)
    station = _station(the_rig, node)
    if not the_rig.unbalances:
        raise UsageError(f"rig {rig!r} has no [[unbalance]] to respond to")
    response = unbalance_response(the_rig, rpm * RPM)
    if plot is not None:
        from rubsim.plots.linear import plot_bode

        _save_figure(plot_bode(response, station), plot)
    out = {"node": node, "speed_rpm": rpm, "peaks_rpm": response.peak_speeds(station)}
    for ax in ("x", "y"):
        out[ax] = {
            "amplitude_um_pp": response.amplitude(station, ax, measure="pk-pk"),
            "phase_lag_deg": response.phase(station, ax),
        }
    if json_out:
        print_json(out)
        return
    peaks = out["peaks_rpm"]
    _console().print(
        f"{rig} at {node}: horizontal peaks {np.round(peaks['horizontal'], 1).tolist()} rpm, "
        f"vertical peaks {np.round(peaks['vertical'], 1).tolist()} rpm; max "
        f"{max(out['x']['amplitude_um_pp']):.2f} / {max(out['y']['amplitude_um_pp']):.2f} µm pk-pk"
    )


def _station(rig, node: str):
    """A label, or a 1-based node number given as text, as the analyses expect it."""
    if node in rig.labels:
        return node
    try:
        n = int(node)
    except ValueError:
        known = ", ".join(sorted(rig.labels)) or "none"
        raise UsageError(f"--node {node!r}: not a label of this rig (labels: {known})") from None
    if not 1 <= n <= rig.n_nodes:
        raise UsageError(f"--node {n}: the rig has nodes 1..{rig.n_nodes}")
    return n - 1


@app.command()
@clean_errors
def simulate(
    rig: RigArg,
    speed: Annotated[float | None, typer.Option("--speed", help="Constant speed, rpm.")] = None,
    duration: Annotated[float, typer.Option("--duration", help="Simulated time, s.")] = 1.0,
    dt: Annotated[float, typer.Option("--dt", help="Time step, s.")] = 1e-4,
    no_rub: Annotated[bool, typer.Option("--no-rub", help="Switch the contact off.")] = False,
    contact: Annotated[str, typer.Option("--contact", help="implicit or explicit.")] = "implicit",
    motor: Annotated[str, typer.Option("--motor", help="balance, pi or none.")] = "balance",
    runup: Annotated[
        str | None,
        typer.Option("--runup", help="START:STOP rpm, a linear run-up/coast-down over --duration."),
    ] = None,
    settle: Annotated[
        float | None,
        typer.Option("--settle", help="Seconds skipped by statistics (default 1 s, or a fifth "
                     "of a run shorter than 5 s)."),
    ] = None,
    clearance: Annotated[float | None, typer.Option("--clearance", help="Override, µm.")] = None,
    friction: Annotated[float | None, typer.Option("--friction", help="Override μ.")] = None,
    contact_stiffness: Annotated[
        float | None, typer.Option("--contact-stiffness", help="Override k_c, MN/m.")
    ] = None,
    initial: Annotated[str, typer.Option("--initial", help="steady or rest.")] = "steady",
    static_state: Annotated[
        str | None,
        typer.Option("--static-state", help="film_equilibrium or linearised (paper eq. 25); "
                     "default: the rig file's [static] state."),
    ] = None,
    out: Annotated[Path | None, typer.Option("--out", help="Results file (.nc).")] = None,
    continue_from: Annotated[
        Path | None, typer.Option("--continue-from", help="Start from the end of this run.")
    ] = None,
    summary_json: Annotated[
        bool, typer.Option("--summary-json", help="Print the run's summary as one JSON object.")
    ] = False,
) -> None:
    """Time simulation of the rub (Newmark, implicit contact). Statistics skip --settle s."""
    from rubsim.config.loader import load_rig
    from rubsim.integrate.newmark import SimulationDiverged
    from rubsim.simulation.options import RunOptions
    from rubsim.simulation.run import simulate as run_simulation

    if (speed is None) == (runup is None):
        raise UsageError("give --speed RPM or --runup START:STOP")
    profile = None
    if runup is not None:
        try:
            a, b = (float(v) for v in runup.split(":"))
        except ValueError:
            raise UsageError(f"--runup {runup!r}: expected START:STOP in rpm") from None
        profile = ((0.0, duration), (a, b))
    options = RunOptions(
        duration=duration, speed_rpm=speed, profile=profile, dt=dt, rub=not no_rub,
        contact_scheme=contact, motor=motor, initial=initial, settle=settle,
        clearance=None if clearance is None else clearance * 1e-6, friction=friction,
        contact_stiffness=None if contact_stiffness is None else contact_stiffness * 1e6,
        static_state=static_state,
    )
    the_rig = load_rig(rig)
    previous = None
    if continue_from is not None:
        from rubsim.simulation.results import SimulationResult

        previous = SimulationResult.load(continue_from)
    try:
        result = _run_with_progress(run_simulation, the_rig, options, previous)
    except SimulationDiverged as err:
        sys.stderr.write(f"error: {err}\n")
        raise SystemExit(3) from None
    if out is not None:
        result.save(out)
    summary = result.summary(options.settle_s)
    attrs = result.dataset.attrs
    summary["static_state"] = attrs.get("static_state", "film_equilibrium")
    if "seal_static_interference_m" in attrs:  # positive: the seal touches at rest
        summary["seal_static_interference_um"] = attrs["seal_static_interference_m"] * 1e6
    if summary_json:
        print_json(summary)
    else:
        _print_summary(summary, out)


def _run_with_progress(run, rig, options, previous=None):
    """Run with a progress bar on stderr when the run is long and stderr is a terminal."""
    if options.n_steps < 50_000 or not sys.stderr.isatty():
        return run(rig, options, continue_from=previous)
    from rich.console import Console
    from rich.progress import Progress

    with Progress(transient=True, console=Console(stderr=True)) as bar:
        task = bar.add_task("simulating", total=1.0)
        return run(rig, options, progress=lambda f: bar.update(task, completed=f),
                   continue_from=previous)


def _print_summary(summary: dict, out: Path | None) -> None:
    from rich.table import Table

    table = Table("quantity", "value", title="simulation summary")
    for key in ("steps", "wall_s", "dof", "contact_fraction", "contact_events",
                "max_normal_force_n", "torsional_rms_urad", "speed_mean_rpm", "speed_ripple_rpm",
                "static_state", "seal_static_interference_um"):
        if key in summary:
            v = summary[key]
            table.add_row(key, f"{v:.4g}" if isinstance(v, float) else str(v))
    for k, v in summary.get("housing_rms_um", {}).items():
        table.add_row(f"housing_rms_um.{k}", f"{v:.4g}")
    for st, v in summary["orbit_pp_um"].items():
        table.add_row(f"orbit_pp_um.{st}", f"x {v['x']:.3f}  y {v['y']:.3f}")
    _console().print(table)
    if out is not None:
        _console().print(f"results written to {out}")


@app.command()
@clean_errors
def report(
    run: Annotated[Path, typer.Argument(help="Results file of a simulation (.nc).")],
    baseline: Annotated[
        Path | None, typer.Option("--baseline", help="Results file of the same run without rub.")
    ] = None,
    out: Annotated[Path, typer.Option("--out", help="Report folder.")] = Path("rubsim-report"),
    settle: Annotated[
        float | None, typer.Option("--settle", help="Seconds skipped (default: the run's).")
    ] = None,
    json_out: JsonOpt = False,
) -> None:
    """Symptom report of a run (compared with its baseline): Markdown, PNG figures, JSON."""
    from rubsim.report.writer import report_json, write_report
    from rubsim.simulation.results import SimulationResult

    result = SimulationResult.load(run)
    base = SimulationResult.load(baseline) if baseline is not None else None
    path = write_report(result, baseline=base, out_dir=out, settle=settle)
    if json_out:
        print_json(report_json(result, baseline=base, settle=settle))
    else:
        _console().print(f"report written to {path}")


@app.command()
@clean_errors
def paper(
    out: Annotated[Path, typer.Option("--out", help="Report folder.")] = Path("rubsim-results"),
    rig: Annotated[str, typer.Option("--rig", help="Rig to study.")] = "modarot",
    duration: Annotated[float, typer.Option("--duration", help="Seconds per run.")] = 10.0,
    dt: Annotated[float, typer.Option("--dt", help="Time step, s.")] = 1e-4,
    settle: Annotated[float, typer.Option("--settle", help="Seconds skipped by statistics.")] = 3.0,
    workers: Annotated[int, typer.Option("--workers", help="Parallel simulations.")] = 2,
    contact: Annotated[
        str, typer.Option("--contact", help="implicit (rubsim) or explicit (the paper's scheme).")
    ] = "implicit",
    json_out: JsonOpt = False,
) -> None:
    """Reproduce the seed paper's study: modal and Bode analyses, six runs, a report."""
    from rubsim.study.paper import StudyOptions, run_paper_study

    opts = StudyOptions(rig=rig, duration=duration, dt=dt, settle=settle, workers=workers,
                        contact_scheme=contact)
    console = _console()
    if not json_out:
        console.print(f"rubsim paper: rig {rig}, 3 speeds x (rub, no rub), {duration:g} s each")
    stage_seen = set()

    def progress(stage: str, fraction: float) -> None:
        if not json_out and stage not in stage_seen:
            stage_seen.add(stage)
            console.print(f"  {stage} ...")

    study = run_paper_study(out, opts, progress=progress)
    if json_out:
        from dataclasses import asdict

        print_json(asdict(study))
        return
    from rich.table import Table

    table = Table("speed, rpm", "finding", "held", title="the paper's findings")
    for f in study.findings:
        table.add_row(f"{f['speed_rpm']:g}", f["claim"], "yes" if f["held"] else "NO")
    console.print(table)
    console.print(f"report: {study.report}  ({study.wall_s:.0f} s)")


def main() -> None:
    """Entry point for ``python -m rubsim``."""
    app()


if __name__ == "__main__":
    main()
