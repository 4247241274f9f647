"""The ``rubsim`` command line: speeds in rpm, vibration in µm and µrad, frequencies in Hz.

Every command prints a one-line ``error: ...`` and exits with code 2 on bad input — an option,
a rig file, a results file, an output path (checked before any computation) or a file the
system refused; a diverging simulation exits with code 3; a finished run whose results could
not be written where asked is written elsewhere (or, streamed, kept in its ``NAME.partial``
folder) and exits with code 4; a bug — any error that is not one of rubsim's own input errors —
is one ``error: internal error`` line and code 1 (set ``RUBSIM_DEBUG=1`` for the traceback).
"""

from __future__ import annotations

import math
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

from rubsim.cli_common import (
    EXIT_DIVERGED,
    EXIT_NOT_SAVED,
    NUMBER,
    RPM,
    WHOLE_NUMBER,
    OneLineErrorGroup,
    UsageError,
    check_bearing_speeds,
    check_speed,
    clean_errors,
    default_modal_speed,
    os_error_line,
    parse_speeds,
    path_value,
    print_json,
)
from rubsim.config import limits as lim
from rubsim.errors import InputError
from rubsim.units import MN_M, UM


def _one_line_warning(message, category, filename, lineno, line=None) -> str:
    return f"warning: {message}\n"


warnings.formatwarning = _one_line_warning

app = typer.Typer(
    cls=OneLineErrorGroup,
    add_completion=False,
    no_args_is_help=True,
    pretty_exceptions_show_locals=False,
    help="Rotor-to-stator rub simulation and diagnostics (speeds in rpm, vibration in µm).",
)

RigArg = Annotated[str, typer.Argument(help="Built-in rig name (see `rubsim rigs`) or a TOML path.")]
JsonOpt = Annotated[bool, typer.Option("--json", help="Print one JSON object on stdout.")]
PlotOpt = Annotated[Path | None, typer.Option("--plot", parser=path_value, help="Write the figure (PNG, PDF, SVG).")]


def _console():
    from rich.console import Console

    return Console(stderr=False)


#: Figure formats ``--plot`` writes (by the file's suffix).
FIGURE_FORMATS = ("png", "pdf", "svg")


def _check_figure_path(path: Path | None, option: str = "--plot") -> Path | None:
    """Refuse an unusable figure destination before computing (see rubsim.atomic)."""
    if path is None:
        return None
    from rubsim.atomic import check_output_file

    target = check_output_file(path, option)
    if target.suffix.lower().lstrip(".") not in FIGURE_FORMATS:
        raise UsageError(f"{option} {str(path)!r}: name the file .png, .pdf or .svg")
    return path


def _save_figure(fig, path: Path) -> None:
    """Write a figure completely or not at all (format from the suffix)."""
    from rubsim.atomic import atomic_path

    try:
        with atomic_path(path) as tmp:
            fig.savefig(tmp, format=path.suffix.lower().lstrip("."), dpi=120,
                        bbox_inches="tight")
    except OSError as err:  # a full disk: the message names the figure, not only the reason
        if err.filename is None:
            err.filename = os.fspath(path)
        raise


def _check_modes(modes: int, rig) -> None:
    """``--modes``: at least 1, at most the rig's number of DOF."""
    if not 1 <= modes <= rig.dofs.size:
        raise UsageError(f"--modes {modes}: give 1 to {rig.dofs.size} (the rig's DOF count)")


@app.command()
@clean_errors
def rigs(
    show: Annotated[
        str | None,
        typer.Option("--show", help="Print this rig (built-in name or rig file) as a rig file, "
                     "every value with its SI unit."),
    ] = None,
) -> None:
    """List the built-in rigs (or print one as a rig file with --show)."""
    from rich.table import Table

    from rubsim.config.loader import builtin_rigs

    if show is not None:
        from rubsim.config.loader import read_rig_file
        from rubsim.config.writer import rig_file_toml

        typer.echo(rig_file_toml(read_rig_file(show)), nl=False)
        return

    table = Table("rig", "description")
    for name, text in builtin_rigs().items():
        table.add_row(name, text)
    _console().print(table)


@app.command()
@clean_errors
def modal(
    rig: RigArg,
    speed: Annotated[
        float | None,
        typer.Option("--speed", parser=NUMBER, help="Spin speed, rpm (default 0; 1000 with oil-film "
                     "bearings)."),
    ] = None,
    modes: Annotated[
        int, typer.Option("--modes", parser=WHOLE_NUMBER, help="Number of modes.")
    ] = 12,
    plot: Annotated[
        Path | None,
        typer.Option("--plot", parser=path_value, help="Folder for one mode-shape figure per mode (PNG)."),
    ] = None,
    json_out: JsonOpt = False,
) -> None:
    """Damped natural frequencies, damping, whirl and kind of the lowest modes at one speed."""
    from rubsim.analysis.modal import modal as run_modal
    from rubsim.config.loader import load_rig

    if speed is not None:
        check_speed(speed, "--speed")
    if plot is not None:
        from rubsim.atomic import check_output_dir

        check_output_dir(plot, "--plot", replaced=False)
    the_rig = load_rig(rig)
    _check_modes(modes, the_rig)
    if speed is None:
        speed = default_modal_speed(the_rig)
    check_bearing_speeds(the_rig, [speed], "--speed")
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
    modes: Annotated[
        int, typer.Option("--modes", parser=WHOLE_NUMBER, help="Number of tracked modes.")
    ] = 12,
    plot: PlotOpt = None,
    json_out: JsonOpt = False,
) -> None:
    """Campbell diagram with tracked modes and the critical speeds (1X crossings)."""
    from rubsim.analysis.campbell import campbell as run_campbell
    from rubsim.config.loader import load_rig

    _check_figure_path(plot)
    the_rig = load_rig(rig)
    _check_modes(modes, the_rig)
    # per speed: eigenvalues, MAC, three labels and a complex shape per mode
    rpm = parse_speeds(speeds, bytes_per_speed=8 + modes * (48 + 16 * the_rig.dofs.size))
    check_bearing_speeds(the_rig, rpm, "--speeds")
    result = run_campbell(the_rig, rpm * RPM, n_modes=modes)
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

    _check_figure_path(plot)
    the_rig = load_rig(rig)
    rpm = parse_speeds(speeds, bytes_per_speed=8 + 16 * the_rig.dofs.size)
    check_bearing_speeds(the_rig, rpm, "--speeds")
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


#: The ``simulate`` option that sets each RunOptions field (messages name the option).
SIMULATE_OPTIONS = {
    "duration": "--duration", "dt": "--dt", "speed": "--speed", "profile": "--runup",
    "settle": "--settle", "clearance": "--clearance", "contact_stiffness": "--contact-stiffness",
    "friction": "--friction", "record_every": "--record-every", "record": "--record",
    "contact_scheme": "--contact", "motor": "--motor", "initial": "--initial",
    "static_state": "--static-state",
}
#: Units of the options whose value RunOptions holds in SI (the message shows both).
_GIVEN_UNITS = {"--clearance": "µm", "--contact-stiffness": "MN/m"}


def option_error(err: Exception, given: dict | None = None,
                 record_rate: float | None = None) -> UsageError:
    """A RunOptions message (``friction: ...``) as the command line's (``--friction: ...``).

    ``given`` holds the values of options given in other units than RunOptions' SI ones
    (shown beside the option); ``record_rate`` names ``--record-rate`` where it set
    ``record_every``.
    """
    field, sep, rest = str(err).partition(": ")
    option = SIMULATE_OPTIONS.get(field.strip())
    if not sep or option is None:
        return UsageError(str(err))
    if option == "--record-every" and record_rate is not None:
        option = f"--record-rate {record_rate:g}"
    value = (given or {}).get(option)
    if value is not None:
        option = f"{option} {value:g} {_GIVEN_UNITS[option]}"
    return UsageError(f"{option}: {rest}")


def steps_per_record(rate_hz: float, dt: float) -> int:
    """``--record-rate HZ`` as the stride ``--record-every N``: N = 1 / (rate dt), whole.

    Raises
    ------
    UsageError
        A rate that is not positive, above 1/dt, or not 1/dt divided by a whole number (the
        nearest rates that are, are named).
    """
    full = 1.0 / dt
    if not rate_hz > 0:
        raise UsageError(f"--record-rate {rate_hz:g}: give a rate > 0 Hz")
    if rate_hz > full * (1 + 1e-9):
        raise UsageError(f"--record-rate {rate_hz:g}: at most {full:g} Hz, every step of "
                         f"--dt {dt:g} s")
    n = full / rate_hz
    if abs(n - round(n)) > 1e-6 * n:
        lo, hi = max(1, math.floor(n)), math.ceil(n)
        raise UsageError(
            f"--record-rate {rate_hz:g}: records are every N-th step of --dt {dt:g} s, i.e. "
            f"{full:g}/N Hz; give {full / lo:g} (N = {lo}) or {full / hi:g} (N = {hi})"
        )
    return round(n)


@app.command()
@clean_errors
def simulate(
    rig: RigArg,
    speed: Annotated[
        float | None, typer.Option("--speed", parser=NUMBER, help="Constant speed, rpm.")
    ] = None,
    duration: Annotated[
        float, typer.Option("--duration", parser=NUMBER, help="Simulated time, s.")
    ] = 1.0,
    dt: Annotated[float, typer.Option("--dt", parser=NUMBER, help="Time step, s.")] = 1e-4,
    no_rub: Annotated[bool, typer.Option("--no-rub", help="Switch the contact off.")] = False,
    contact: Annotated[str, typer.Option("--contact", help="implicit or explicit.")] = "implicit",
    motor: Annotated[str, typer.Option("--motor", help="balance, pi or none.")] = "balance",
    runup: Annotated[
        str | None,
        typer.Option("--runup", help="START:STOP rpm, a linear run-up/coast-down over --duration."),
    ] = None,
    settle: Annotated[
        float | None,
        typer.Option("--settle", parser=NUMBER, help="Seconds skipped by statistics "
                     "(default 1 s, or a fifth of a run shorter than 5 s)."),
    ] = None,
    clearance: Annotated[
        float | None,
        typer.Option("--clearance", parser=NUMBER, help="Override the clearance, µm."),
    ] = None,
    friction: Annotated[
        float | None,
        typer.Option("--friction", parser=NUMBER, help="Override the friction coefficient μ."),
    ] = None,
    contact_stiffness: Annotated[
        float | None,
        typer.Option("--contact-stiffness", parser=NUMBER, help="Override k_c, MN/m."),
    ] = None,
    initial: Annotated[str, typer.Option("--initial", help="steady or rest.")] = "steady",
    static_state: Annotated[
        str | None,
        typer.Option("--static-state", help="film_equilibrium or linearised (paper eq. 25); "
                     "default: the rig file's [static] state."),
    ] = None,
    out: Annotated[
        Path | None, typer.Option("--out", parser=path_value, help="Results file (.nc).")
    ] = None,
    continue_from: Annotated[
        Path | None,
        typer.Option("--continue-from", parser=path_value, help="Start from the end of this run."),
    ] = None,
    summary_json: Annotated[
        bool, typer.Option("--summary-json", help="Print the run's summary as one JSON object.")
    ] = False,
    record_every: Annotated[
        int | None, typer.Option("--record-every", parser=WHOLE_NUMBER,
                                 help="Keep every N-th step (default 1: all).")
    ] = None,
    record_rate: Annotated[
        float | None, typer.Option("--record-rate", parser=NUMBER,
                                   help="Records per second, Hz (instead of --record-every: "
                                   "1/dt divided by a whole number).")
    ] = None,
    record: Annotated[
        str, typer.Option("--record", help="Probe groups: all, or some of rotor,torsion,"
                          "housing,contact,speed,motor.")
    ] = "all",
    allow_speed_change: Annotated[
        bool, typer.Option("--allow-speed-change",
                           help="--continue-from may start at another speed than it ended.")
    ] = False,
    strict: Annotated[
        bool, typer.Option("--strict", help="Stop (exit 3) at the first Newton solve of the "
                           "contact force that does not converge (default: warn once).")
    ] = False,
) -> None:
    """Time simulation of the rub (Newmark, implicit contact). Statistics skip --settle s."""
    from rubsim.config.loader import load_rig
    from rubsim.integrate.newmark import SimulationDiverged
    from rubsim.simulation.budget import STREAM_MIN_STEPS
    from rubsim.simulation.options import RunOptions
    from rubsim.simulation.records import parse_groups
    from rubsim.simulation.results import SimulationResult
    from rubsim.simulation.run import simulate as run_simulation
    from rubsim.simulation.writer import RecordsKept

    if (speed is None) == (runup is None):
        raise UsageError("give --speed RPM or --runup START:STOP")
    profile = None
    if speed is not None:
        check_speed(speed, "--speed")
    if runup is not None:
        try:
            a, b = (float(v) for v in runup.split(":"))
        except ValueError:
            raise UsageError(f"--runup {runup!r}: expected START:STOP in rpm") from None
        check_speed(a, "--runup START")
        check_speed(b, "--runup STOP")
        profile = ((0.0, duration), (a, b))
    if record_every is not None and record_rate is not None:
        raise UsageError("give --record-every N or --record-rate HZ, not both")
    # RunOptions names its fields in its messages; the user reads the options given
    given = {"--clearance": clearance, "--contact-stiffness": contact_stiffness}
    try:
        if record_rate is not None:
            lim.DT.check(dt, "dt")  # before the rate is turned into steps of it
        every = record_every if record_rate is None else steps_per_record(record_rate, dt)
        options = RunOptions(
            duration=duration, speed_rpm=speed, profile=profile, dt=dt, rub=not no_rub,
            contact_scheme=contact, motor=motor, initial=initial, settle=settle,
            clearance=None if clearance is None else clearance * UM, friction=friction,
            contact_stiffness=None if contact_stiffness is None else contact_stiffness * MN_M,
            record_every=1 if every is None else every, record=parse_groups(record),
            allow_speed_change=allow_speed_change, static_state=static_state, strict=strict,
        )
    except InputError as err:
        raise option_error(err, given, record_rate) from None
    if out is not None:
        from rubsim.atomic import check_output_file

        check_output_file(out, "--out")
    the_rig = load_rig(rig)
    try:
        options.check_rig(the_rig)
    except InputError as err:
        raise option_error(err, given) from None
    previous = None
    if continue_from is not None:
        from rubsim.simulation.results_file import check_continuable

        previous = SimulationResult.load(continue_from)
        check_continuable(previous.dataset, continue_from)
    # long runs stream their records to --out as they go; short ones are saved once at the end
    stream_to = out if out is not None and options.n_steps > STREAM_MIN_STEPS else None
    try:
        result = _run_with_progress(run_simulation, the_rig, options, previous, stream_to,
                                    saved_to=out)
    except SimulationDiverged as err:
        sys.stderr.write(f"error: {err}\n")
        raise SystemExit(EXIT_DIVERGED) from None
    except RecordsKept as err:  # finished, but the segments could not be joined into --out
        result, where, failure = SimulationResult.load(err.folder), None, err
    else:
        # a streamed run is already in its file; a short one is saved now (beside, if need be)
        where, failure = (out, None) if stream_to is not None else _save_result(result, out)
    summary = result.summary(options.settle_s)
    attrs = result.attrs
    summary["static_state"] = attrs.get("static_state", "film_equilibrium")
    if "seal_static_interference_m" in attrs:  # positive: the seal touches at rest
        summary["seal_static_interference_um"] = attrs["seal_static_interference_m"] / UM
    if summary_json:
        print_json(summary)
    else:
        _print_summary(summary, where)
    if failure is not None:
        if isinstance(failure, RecordsKept):  # its message says where the records are
            sys.stderr.write(f"error: could not write {out} ({os_error_line(failure)}; "
                             f"rubsim report and --continue-from read that folder)\n")
            raise SystemExit(EXIT_NOT_SAVED)
        kept = (f"the results were written to {where} instead" if where is not None else
                "nor could a copy be written in the current or the temporary folder; only the "
                "summary is left")
        sys.stderr.write(f"error: could not write {out} ({os_error_line(failure)}); {kept}\n")
        raise SystemExit(EXIT_NOT_SAVED)


def _save_result(result, out: Path | None) -> tuple[Path | None, OSError | None]:
    """Save a finished run at ``out``, or beside it (current folder, temp folder) if that fails.

    Returns where it was written (None: nowhere) and the error at ``out`` (None: none).
    """
    from rubsim.atomic import save_with_fallback

    if out is None:
        return None, None
    try:
        return save_with_fallback(result.save, out)
    except Exception as err:  # noqa: BLE001 -- save_with_fallback raises only OSError or
        return None, err  # OutputPathError; either way the summary must still be printed


def _run_with_progress(run, rig, options, previous=None, out=None, saved_to=None):
    """Run with the phase and a progress bar on stderr when stderr is a terminal.

    ``out``: the file the records stream to; ``saved_to``: the file a short run is saved to
    at the end (its free disk is checked first, too)."""
    from rubsim.simulation.budget import check_fits, cpu_note, estimate

    est = estimate(rig, options, streamed=out is not None)
    check_fits(est, out, options.record_every)
    if saved_to is not None and out is None:  # a short run saved whole at the end: its disk
        check_fits(estimate(rig, options, streamed=True), saved_to, options.record_every)
    if est.seconds > 30:
        sys.stderr.write(f"note: {cpu_note(est)}\n")
    if not sys.stderr.isatty():
        return run(rig, options, continue_from=previous, out=out)
    from rich.console import Console
    from rich.progress import Progress

    with Progress(transient=True, console=Console(stderr=True)) as bar:
        task = bar.add_task("simulating", total=1.0)
        return run(rig, options, progress=lambda f: bar.update(task, completed=f),
                   phase=lambda text: bar.update(task, description=text),
                   continue_from=previous, out=out)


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
    for st, v in summary.get("orbit_pp_um", {}).items():
        table.add_row(f"orbit_pp_um.{st}", f"x {v['x']:.3f}  y {v['y']:.3f}")
    if summary.get("counters"):
        table.add_row("integrator", ", ".join(f"{k} {v}" for k, v in summary["counters"].items()))
    if summary.get("message"):
        table.add_row("status", f"{summary['status']}: {summary['message']}")
    _console().print(table)
    if out is not None:
        _console().print(f"results written to {out}")


@app.command()
@clean_errors
def report(
    run: Annotated[Path, typer.Argument(help="Results file of a simulation (.nc).")],
    baseline: Annotated[
        Path | None, typer.Option("--baseline", parser=path_value, help="Results file of the same run without rub.")
    ] = None,
    out: Annotated[
        Path, typer.Option("--out", parser=path_value, help="Report folder (new, or a previous report: replaced).")
    ] = Path("rubsim-report"),
    settle: Annotated[
        float | None,
        typer.Option("--settle", parser=NUMBER, help="Seconds skipped (default: the run's)."),
    ] = None,
    json_out: JsonOpt = False,
) -> None:
    """Symptom report of a run (compared with its baseline): Markdown, PNG figures, JSON."""
    from rubsim.atomic import check_output_dir
    from rubsim.report.writer import report_json, write_report
    from rubsim.simulation.options import check_settle
    from rubsim.simulation.results import SimulationResult

    target = check_output_dir(out, "--out").resolve()
    for given in (run, baseline):
        if given is not None and target in Path(given).resolve().parents:
            raise UsageError(f"{given} is inside --out {str(out)!r}, which is replaced as a "
                             "whole; give another --out")
    result = SimulationResult.load(run)
    base = SimulationResult.load(baseline) if baseline is not None else None
    if settle is not None:
        for r in (result, base) if base is not None else (result,):
            t = r.time
            try:
                check_settle(settle, float(t[-1] - t[0]))
            except InputError as err:
                raise UsageError(f"--{err}") from None  # "settle: ..." names --settle
    path = write_report(result, baseline=base, out_dir=out, settle=settle)
    if json_out:
        print_json(report_json(result, baseline=base, settle=settle))
    else:
        _console().print(f"report written to {path}")


@app.command()
@clean_errors
def paper(
    out: Annotated[
        Path,
        typer.Option("--out", parser=path_value,
                     help="Report folder (new, or a previous report: replaced)."),
    ] = Path("rubsim-results"),
    rig: Annotated[str, typer.Option("--rig", help="Rig to study.")] = "modarot",
    duration: Annotated[
        float, typer.Option("--duration", parser=NUMBER, help="Seconds per run.")
    ] = 10.0,
    dt: Annotated[float, typer.Option("--dt", parser=NUMBER, help="Time step, s.")] = 1e-4,
    settle: Annotated[
        float,
        typer.Option("--settle", parser=NUMBER,
                     help="Start of the statistics window, s (to the end of each run)."),
    ] = 3.0,
    workers: Annotated[
        int, typer.Option("--workers", parser=WHOLE_NUMBER, help="Parallel simulations.")
    ] = 2,
    contact: Annotated[
        str,
        typer.Option(
            "--contact",
            help="both (rubsim's implicit contact leading, the paper's explicit beside it), "
            "implicit or explicit.",
        ),
    ] = "both",
    json_out: JsonOpt = False,
) -> None:
    """Reproduce the seed paper's study: modal and Bode analyses, rub / no-rub runs, a report."""
    from rubsim.atomic import atomic_dir, check_output_dir
    from rubsim.simulation.options import check_settle
    from rubsim.study.paper import SCHEMES, StudyOptions, run_paper_study

    if contact not in ("both", *SCHEMES):
        raise UsageError(f"--contact must be both, implicit or explicit, got {contact!r}")
    schemes = SCHEMES if contact == "both" else (contact,)
    try:
        check_settle(settle, duration)
    except InputError as err:
        raise UsageError(f"--{err}") from None  # "settle: ..." names --settle
    if workers < 1:
        raise UsageError(f"--workers {workers}: give 1 or more")
    try:
        opts = StudyOptions(rig=rig, duration=duration, dt=dt, settle=settle, workers=workers,
                            contact_schemes=schemes)
    except InputError as err:  # StudyOptions validates the values: each message names one
        field, sep, rest = str(err).partition(": ")
        raise UsageError(f"--{field.replace('_', '-')}: {rest}" if sep and " " not in field
                         else str(err)) from None
    target = check_output_dir(out, "--out")
    console = _console()
    if not json_out:
        console.print(
            f"rubsim paper: rig {rig}, 3 speeds x (rub, no rub) x {', '.join(schemes)} contact, "
            f"{duration:g} s each, statistics from {settle:g} s"
        )
    stage_seen = set()

    def progress(stage: str, fraction: float) -> None:
        if not json_out and stage not in stage_seen:
            stage_seen.add(stage)
            console.print(f"  {stage} ...")

    with atomic_dir(target) as staging:  # built beside the target, swapped in when complete
        study = run_paper_study(staging, opts, progress=progress)
        study.report = str(out / Path(study.report).relative_to(staging))
        _retarget(staging, out)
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


@app.command()
@clean_errors
def sweep(
    rig: RigArg,
    vary: Annotated[
        list[str],
        typer.Option("--vary", help="NAME=START:STOP:N or NAME=A,B,C (repeat): speed (rpm) or "
                     "a rig-file path such as contact.clearance=0.5um:3um:6."),
    ],
    out: Annotated[
        Path, typer.Option("--out", parser=path_value,
                           help="Zarr store (a folder); re-running resumes it.")
    ],
    duration: Annotated[
        float, typer.Option("--duration", parser=NUMBER, help="Simulated time per point, s.")
    ] = 2.0,
    settle: Annotated[
        float | None,
        typer.Option("--settle", parser=NUMBER, help="Statistics start, s (default 1 s, or a "
                     "fifth of a shorter run)."),
    ] = None,
    speed: Annotated[
        float | None,
        typer.Option("--speed", parser=NUMBER, help="Speed when not varied, rpm."),
    ] = None,
    dt: Annotated[float, typer.Option("--dt", parser=NUMBER, help="Time step, s.")] = 1e-4,
    design: Annotated[str, typer.Option("--design", help="grid, random or lhs.")] = "grid",
    samples: Annotated[
        int | None,
        typer.Option("--samples", parser=WHOLE_NUMBER, help="Points of a random/lhs design."),
    ] = None,
    seed: Annotated[
        int, typer.Option("--seed", parser=WHOLE_NUMBER, help="Seed of a random/lhs design.")
    ] = 0,
    scheduler: Annotated[
        str | None, typer.Option("--scheduler", help="tcp://host:port of a dask cluster.")
    ] = None,
    workers: Annotated[
        int | None,
        typer.Option("--workers", parser=WHOLE_NUMBER, help="Local workers (default: cores)."),
    ] = None,
    revolutions: Annotated[
        int, typer.Option("--revolutions", parser=WHOLE_NUMBER,
                          help="Poincaré samples kept per point.")
    ] = 64,
    records: Annotated[
        Path | None,
        typer.Option("--records", parser=path_value, help="Folder: one results file per point."),
    ] = None,
    retry_failed: Annotated[
        bool, typer.Option("--retry-failed", help="Re-run points recorded as failed.")
    ] = False,
    contact: Annotated[str, typer.Option("--contact", help="implicit or explicit.")] = "implicit",
    motor: Annotated[str, typer.Option("--motor", help="balance, pi or none.")] = "balance",
    figures: Annotated[
        Path | None,
        typer.Option("--figures", parser=path_value,
                     help="Folder for the regime map, bifurcation diagram and waterfall."),
    ] = None,
    json_out: JsonOpt = False,
) -> None:
    """Parameter sweep on dask: regimes, Poincaré samples, ½X..3X per point, in a Zarr store."""
    from rubsim.sweep.command import run_command

    run_command(rig, vary, duration=duration, settle=settle, speed=speed, dt=dt, design=design,
                samples=samples, seed=seed, out=out, scheduler=scheduler, workers=workers,
                revolutions=revolutions, records=records, retry_failed=retry_failed,
                contact=contact, motor=motor, figures=figures, json_out=json_out)


def _retarget(staging: Path, out: Path) -> None:
    """Paths into the staging folder, in the study's JSON, name the final folder instead."""
    from rubsim.atomic import write_text_atomic

    for path in staging.rglob("*.json"):
        text = path.read_text(encoding="utf-8")
        if str(staging) in text:
            write_text_atomic(path, text.replace(str(staging), str(out)))


def main() -> None:
    """Entry point for ``python -m rubsim``."""
    app()


if __name__ == "__main__":
    main()
