"""Wall time of the README's main command, ``rubsim paper`` (plain script).

``python benchmarks/bench_paper.py [--cold] [--workers N] [--repeat K]`` runs
``python -m rubsim paper`` in a fresh process K times (warm: numba's on-disk cache as it is;
cold: ``NUMBA_CACHE_DIR`` pointed at an empty folder, so every kernel compiles) and prints,
per run, the whole command's wall and CPU time (parent and workers), its peak RSS, the
machine's load average before and after (the machine may be shared: wall times grow with the
load, CPU times much less), and the study's own stages from ``study.json``: the time before
the study starts (interpreter, imports), linear analyses, kernel warm-up in the parent, the
pool's wall time, and the CPU seconds per stage summed over the worker jobs (simulate, judge,
figures) and of the Campbell diagram drawn in the parent meanwhile. The best run is printed
last.

Targets (issue 9 / README): cold <= 2 min on 2 cores; warm <= 5 s is the aim.
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import subprocess
import sys
import tempfile
import time
from collections import Counter
from pathlib import Path


def run(cold: bool, workers: int) -> dict:
    """One ``rubsim paper`` run in a subprocess; returns the timings."""
    with tempfile.TemporaryDirectory() as tmp:
        env = dict(os.environ)
        if cold:
            env["NUMBA_CACHE_DIR"] = str(Path(tmp) / "numba")
        load0 = os.getloadavg()[0]
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        t0 = time.perf_counter()
        subprocess.run([sys.executable, "-m", "rubsim", "paper", "--out", str(Path(tmp) / "r"),
                        "--workers", str(workers), "--json"], check=True, env=env,
                       stdout=subprocess.DEVNULL)
        wall = time.perf_counter() - t0
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        study = json.loads((Path(tmp) / "r" / "study.json").read_text())
    t = study["timings_s"]
    cpu = Counter()
    for job in t["jobs"]:
        cpu.update(job["cpu"])
    return {"wall_s": wall, "load_before": load0, "load_after": os.getloadavg()[0],
            "cpu_s": (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime),
            "peak_rss_mb": after.ru_maxrss / 1024, "outside_study_s": wall - study["wall_s"],
            "linear_s": t["linear"], "warm_kernels_s": t["warm_kernels"],
            "pool_wall_s": t["pool_wall"], "worker_cpu_s": dict(cpu),
            "campbell_cpu_s": sum(t["campbell_cpu"].values()), "jobs": len(t["jobs"])}


def show(out: dict, label: str) -> None:
    """Print one run's numbers."""
    print(f"{label}: {out['wall_s']:.1f} s wall, {out['cpu_s']:.1f} s CPU, peak RSS (largest process) "
          f"{out['peak_rss_mb']:.0f} MB (load average {out['load_before']:.1f} -> "
          f"{out['load_after']:.1f})")
    print(f"  before the study {out['outside_study_s']:.1f} s, linear {out['linear_s']:.1f} s, "
          f"kernel warm-up {out['warm_kernels_s']:.1f} s, pool {out['pool_wall_s']:.1f} s "
          f"({out['jobs']} jobs, {sum(out['worker_cpu_s'].values()) / out['pool_wall_s']:.2f} "
          f"worker CPU-seconds per second of the pool; worker CPU "
          + ", ".join(f"{k} {v:.1f} s" for k, v in out["worker_cpu_s"].items())
          + f"; Campbell and linear figures {out['campbell_cpu_s']:.1f} s CPU in the parent)")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cold", action="store_true", help="empty numba cache")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--repeat", type=int, default=1)
    args = parser.parse_args()
    kind = f"rubsim paper ({'cold' if args.cold else 'warm'}, {args.workers} workers)"
    runs = []
    for k in range(args.repeat):
        runs.append(run(args.cold, args.workers))
        show(runs[-1], f"{kind} run {k + 1}")
    if args.repeat > 1:
        show(min(runs, key=lambda r: r["wall_s"]), f"{kind} best of {args.repeat}")


if __name__ == "__main__":
    main()
