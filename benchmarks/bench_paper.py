"""Wall time of the README's main command, ``rubsim paper`` (plain script).

``python benchmarks/bench_paper.py [--cold] [--workers N]`` runs ``python -m rubsim paper``
in a fresh process (warm: numba's on-disk cache as it is; cold: ``NUMBA_CACHE_DIR`` pointed
at an empty folder, so every kernel compiles) and prints the whole command's wall time, the
machine's load average before and after (the machine may be shared), and the study's own
stage times from ``study.json``: linear analyses, kernel warm-up in the parent, the pool of
(speed, scheme) pairs, and the summed worker time per stage (simulate, judge, figures), whose
ratio to the pool's wall time is the pool's parallel speed-up.

Targets (issue 9 / README): cold <= 2 min on 2 cores; warm <= 5 s is the aim.
"""

from __future__ import annotations

import argparse
import json
import os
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
        t0 = time.perf_counter()
        subprocess.run([sys.executable, "-m", "rubsim", "paper", "--out", tmp, "--workers",
                        str(workers), "--json"], check=True, env=env, stdout=subprocess.DEVNULL)
        wall = time.perf_counter() - t0
        study = json.loads((Path(tmp) / "study.json").read_text())
    stages = Counter()
    for t in study["timings_s"]["pairs_cpu"].values():
        stages.update(t)
    pool = study["timings_s"]["pairs_wall"]
    return {"wall_s": wall, "load_before": load0, "load_after": os.getloadavg()[0],
            "linear_s": study["timings_s"]["linear"],
            "warm_kernels_s": study["timings_s"]["warm_kernels"], "pool_wall_s": pool,
            "worker_s": dict(stages), "pool_speedup": sum(stages.values()) / pool}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cold", action="store_true", help="empty numba cache")
    parser.add_argument("--workers", type=int, default=2)
    args = parser.parse_args()
    out = run(args.cold, args.workers)
    print(f"rubsim paper ({'cold' if args.cold else 'warm'}, {args.workers} workers): "
          f"{out['wall_s']:.1f} s wall (load average {out['load_before']:.1f} -> "
          f"{out['load_after']:.1f})")
    print(f"  linear {out['linear_s']:.1f} s, kernel warm-up {out['warm_kernels_s']:.1f} s, "
          f"pool {out['pool_wall_s']:.1f} s (speed-up {out['pool_speedup']:.2f}x over "
          + ", ".join(f"{k} {v:.1f} s" for k, v in out["worker_s"].items()) + ")")


if __name__ == "__main__":
    main()
