"""What a run will cost before it starts: steps, memory, file size and wall time.

The wall-time model is per step and linear in the DOF count, fitted to
``benchmarks/bench_newmark.py`` and the MODAROT rig (one core): ~3 µs of fixed cost per step
(the contact Newton, the recording) plus 0.024 µs per DOF (the banded solves), i.e. ~6 µs at
121 DOF, ~8 µs at 206 and ~120 µs at 5006. File sizes use the record layout
(:class:`~rubsim.simulation.records.RecordPlan`) at half its raw size: shuffle + zlib gave
0.41 on MODAROT. The estimates are for refusing runs that cannot fit and for telling the
user what is coming, not for planning to the second.
"""

from __future__ import annotations

import shutil
from dataclasses import dataclass
from pathlib import Path

from rubsim.errors import InputError
from rubsim.simulation.options import RunOptions

#: Per-step cost model, µs: fixed + per DOF.
STEP_US_FIXED = 3.0
STEP_US_PER_DOF = 0.024
#: Compressed file size over raw record size (measured 0.41 on MODAROT; margin kept).
COMPRESSION_RATIO = 0.5
#: Longest run accepted, steps (about 2 hours at MODAROT's 6 µs per step).
MAX_STEPS = 1_000_000_000
#: Share of the available memory a run may plan to use.
MEMORY_SHARE = 0.8
#: Memory of the imported libraries and the model, bytes (measured ~270 MB).
BASE_MEMORY = 300 * 2**20
#: Steps per chunk of the step loop (records of one chunk are in memory at once).
CHUNK_STEPS = 50_000
#: The command line streams a run to ``--out`` only past this many steps; a shorter run (the
#: paper's 10 s at 1e-4 s, ~40 MB of records in memory) is written once at the end, which is
#: ~1 s faster than five segments and their join.
STREAM_MIN_STEPS = 100_000


@dataclass(frozen=True)
class RunEstimate:
    """The predicted size of a run.

    Attributes
    ----------
    steps, records, dof : int
    record_bytes : int
        Bytes per record in memory (float64).
    file_bytes : int
        Expected results file size (0 when nothing is written).
    memory_bytes : int
        Expected peak memory of the process.
    seconds : float
        Expected wall time of the step loop.
    """

    steps: int
    records: int
    dof: int
    record_bytes: int
    file_bytes: int
    memory_bytes: int
    seconds: float


def estimate(rig, opts: RunOptions, streamed: bool) -> RunEstimate:
    """Predict steps, memory, file size and wall time of a run of ``rig``."""
    from rubsim.simulation.records import RecordPlan

    plan = RecordPlan.of(rig, opts.record, opts.record_every)
    ratio = opts.duration / opts.dt  # float: a huge ratio must not overflow here
    steps = int(min(ratio, 1e18))
    records = steps // opts.record_every + 1
    mem_record = plan.bytes_per_record(in_file=False)
    file_record = plan.bytes_per_record(in_file=True)
    file_bytes = int(records * file_record * COMPRESSION_RATIO) if streamed else 0
    # one chunk of the integrator's per-step arrays, the probed displacements and the
    # recorded velocities (the drive rz only) in memory
    chunk = CHUNK_STEPS * 8 * (12 + plan.probes.size + plan.velocity_probes.size)
    kept = 0 if streamed else 3 * records * mem_record  # parts, joined, dataset
    seconds = steps * (STEP_US_FIXED + STEP_US_PER_DOF * rig.dofs.size) * 1e-6
    return RunEstimate(steps, records, rig.dofs.size, mem_record, file_bytes,
                       BASE_MEMORY + chunk + kept, seconds)


def available_memory() -> int | None:
    """Memory the system can still give, bytes (Linux ``MemAvailable``; None if unknown)."""
    try:
        with open("/proc/meminfo") as f:
            for line in f:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except OSError:
        pass
    return None


def _existing_parent(path: Path) -> Path:
    path = path.absolute()
    while not path.exists() and path != path.parent:
        path = path.parent
    return path


def _size(n: float) -> str:
    for unit, scale in (("TB", 1e12), ("GB", 1e9), ("MB", 1e6)):
        if n >= scale:
            return f"{n / scale:.3g} {unit}"
    return f"{n / 1e3:.3g} kB"


def duration_text(seconds: float) -> str:
    """``42 s``, ``3.5 min``, ``2.1 h``, ``12 days``."""
    if seconds < 120:
        return f"{seconds:.2g} s"
    if seconds < 7200:
        return f"{seconds / 60:.2g} min"
    if seconds < 172800:
        return f"{seconds / 3600:.2g} h"
    return f"{seconds / 86400:.3g} days"


def check_fits(est: RunEstimate, out: str | Path | None, every: int = 1) -> None:
    """Refuse, in one line with the numbers, a run that cannot fit.

    Raises
    ------
    ValueError
        Too many steps, more memory than available, or a file larger than the free space.
    """
    if est.steps > MAX_STEPS:
        raise InputError(
            f"run size: {est.steps:.3g} steps (duration / dt) is more than the limit of "
            f"{MAX_STEPS:.0e} (about {duration_text(est.seconds)} at {est.dof} DOF); "
            f"shorten --duration or lengthen --dt"
        )
    free = available_memory()
    if free is not None and est.memory_bytes > MEMORY_SHARE * free:
        hint = ("use --record-every or fewer --record groups" if out is not None else
                "give --out FILE (records stream to disk) or --record-every "
                f"{max(2, int(est.memory_bytes / (MEMORY_SHARE * free) * every) + 1)}")
        raise InputError(
            f"run size: {est.records:.3g} records need about {_size(est.memory_bytes)} of "
            f"memory, {_size(free)} available; {hint}"
        )
    if out is not None:
        disk = shutil.disk_usage(_existing_parent(Path(out))).free
        need = 2 * est.file_bytes  # the segments and the joined file, at the end
        if need > disk:
            factor = int(need / max(disk, 1) * every) + 1
            raise InputError(
                f"run size: the results file will be about {_size(est.file_bytes)} "
                f"(twice that while it is joined), {_size(disk)} free at "
                f"{_existing_parent(Path(out))}; use --record-every {factor} or fewer "
                f"--record groups"
            )


def cpu_note(est: RunEstimate) -> str:
    """One line saying what is coming: steps, time, file size."""
    text = f"{est.steps:,} steps at {est.dof} DOF, about {duration_text(est.seconds)}"
    if est.file_bytes:
        text += f", results file about {_size(est.file_bytes)}"
    return text
