"""Memory, file size and fixed cost of `rubsim simulate` (plain script, whole processes).

``python benchmarks/bench_memory.py [--long 600]`` runs ``rubsim simulate modarot --speed 700``
as child processes of this script and prints:

- peak RSS (the child's own ``ru_maxrss``) of 5 s and 40 s runs streamed with ``--out``, their
  ratio (target <= 1.15) and, for comparison, the same two runs kept in memory (no ``--out``);
- peak RSS of a ``--long`` s streamed run (default 600 s = 6 M steps; target <= 400 MB) and
  its wall time;
- MB of results file per simulated second at default settings (target <= 1 MB/s);
- whole-process wall time of a warm 100k-step run (10 s at dt = 1e-4 s, no ``--out``; target
  <= 1.0 s), best of 3, after one warm-up run that fills the numba cache.

Set ``PYTHONPATH`` to the checkout to measure. The machine's load average is printed: on a
shared machine wall times grow with it, RSS does not.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

BASE = [sys.executable, "-m", "rubsim", "simulate", "modarot", "--speed", "700"]


def run(args: list[str]) -> tuple[float, float]:
    """(wall s, peak RSS MB) of one child process."""
    t0 = time.perf_counter()
    proc = subprocess.Popen(BASE + args, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    _pid, status, usage = os.wait4(proc.pid, 0)
    wall = time.perf_counter() - t0
    if os.waitstatus_to_exitcode(status) != 0:
        raise RuntimeError(f"{' '.join(args)} failed: {proc.stderr.read().decode()[-500:]}")
    proc.stderr.close()
    return wall, usage.ru_maxrss / 1024.0


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--long", type=float, default=600.0, help="Long run, simulated s.")
    args = parser.parse_args()
    print(f"load average at start: {os.getloadavg()[0]:.2f} on {os.cpu_count()} cores")
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp)
        run(["--duration", "0.1"])  # warm the numba cache
        rss = {}
        for d in (5, 40):
            _w, rss[d] = run(["--duration", str(d), "--out", str(out / f"r{d}.nc")])
            _w, rss[f"mem{d}"] = run(["--duration", str(d)])
        print(f"peak RSS streamed (--out): 5 s {rss[5]:.0f} MB, 40 s {rss[40]:.0f} MB, "
              f"ratio {rss[40] / rss[5]:.3f} (target <= 1.15)")
        print(f"peak RSS in memory (no --out): 5 s {rss['mem5']:.0f} MB, 40 s "
              f"{rss['mem40']:.0f} MB, ratio {rss['mem40'] / rss['mem5']:.3f}")
        size = (out / "r40.nc").stat().st_size
        print(f"results file: {size / 1e6:.1f} MB for 40 s = {size / 1e6 / 40:.3f} MB per "
              f"simulated second (target <= 1)")
        walls = [run(["--duration", "10"])[0] for _ in range(3)]
        print(f"warm 100k-step simulate, whole process: best {min(walls):.2f} s of "
              f"{', '.join(f'{w:.2f}' for w in walls)} (target <= 1.0 s)")
        wall, peak = run(["--duration", f"{args.long:g}", "--out", str(out / "long.nc")])
        size = (out / "long.nc").stat().st_size
        print(f"{args.long:g} s streamed run: peak RSS {peak:.0f} MB (target <= 400), wall "
              f"{wall:.1f} s, file {size / 1e6:.0f} MB ({size / 1e6 / args.long:.3f} MB/s)")
    print(f"load average at end: {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    main()
