"""Timing of the linear analyses on a 330-DOF rotor (66 nodes x 5 DOF).

Plain script: ``python benchmarks/bench_linear.py``. Prints wall-clock seconds (best of
``--repeat`` runs) and the ratio to the targets: a Campbell diagram of 31 speeds tracking the
12 lowest modes in <= 2 s and an unbalance response at 200 speeds in <= 1 s. Only times
measured in this run are printed and compared. (Issue 2 quoted 8.9 s for ROSS 3.1.0 on a
comparable, not identical, case measured on another machine; it is no measurement of this
script, so no ratio to it is printed.)

The rotor: a 1.5 m steel shaft of 60 mm diameter in 65 Timoshenko elements, two disks, on two
short (Ocvirk) journal bearings carrying the rotor weight, or on constant bearings with
cross-coupled stiffness (``--bearings constant``).
"""

from __future__ import annotations

import os

# One core, as the targets state: a multi-threaded BLAS only adds contention on these small
# dense ARPACK steps (set before numpy is imported).
for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")
if hasattr(os, "sched_setaffinity"):
    os.sched_setaffinity(0, {min(os.sched_getaffinity(0))})

import argparse
import time

import numpy as np

from rubsim.analysis.campbell import campbell
from rubsim.analysis.static import support_reactions
from rubsim.analysis.unbalance import unbalance_response
from rubsim.elements.bearings import ConstantBearing, ShortJournalBearing
from rubsim.elements.disk import disk_inertia_from_geometry
from rubsim.model.components import Disk, Material, ShaftElement
from rubsim.model.rig import BearingSupport, Rig, Unbalance
from rubsim.units import RPM

STEEL = Material("steel", E=211e9, G=81.2e9, rho=7810.0)


def benchmark_rig(bearings: str = "journal", n_nodes: int = 66) -> Rig:
    """The benchmark rotor, built from the dataclasses (SI units)."""
    n_el, length = n_nodes - 1, 1.5
    elements = tuple(ShaftElement(i, length / n_el, 0.06, 0.0, STEEL) for i in range(n_el))
    nodes = (n_nodes // 3, 2 * n_nodes // 3)
    disks = tuple(Disk(n, *disk_inertia_from_geometry(0.35, 0.06, 0.07, 7810.0)) for n in nodes)
    journals = (2, n_nodes - 3)
    rigid = tuple(BearingSupport(j, ConstantBearing(1e9, 0, 0, 1e9)) for j in journals)
    rig = Rig(
        name="bench330",
        n_nodes=n_nodes,
        node_z=np.linspace(0.0, length, n_nodes),
        elements=elements,
        disks=disks,
        bearings=rigid,
        unbalances=(Unbalance(nodes[0], 1e-4), Unbalance(nodes[1], 1e-4, np.pi / 2)),
        labels={"disk1": nodes[0], "disk2": nodes[1]},
    )
    if bearings == "journal":
        loads = support_reactions(rig)
        models = [ShortJournalBearing(0.06, 0.02, 60e-6, 0.03, w) for w in loads]
    else:
        models = [ConstantBearing(2e7, 4e6, -4e6, 3e7, 2e3, 0, 0, 3e3) for _ in journals]
    supports = (
        BearingSupport(j, m, None, f"b{k}") for k, (j, m) in enumerate(zip(journals, models))
    )
    return rig.replace(bearings=tuple(supports))


def _best(fn, repeat: int) -> tuple[float, object]:
    best, out = np.inf, None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t0)
    return best, out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--bearings", choices=("journal", "constant"), default="journal")
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    rig = benchmark_rig(args.bearings)
    print(f"rotor: {rig.dofs.size} DOF, bearings: {args.bearings}")
    speeds = np.linspace(500, 10000, 31) * RPM
    t_c, res = _best(lambda: campbell(rig, speeds, n_modes=12), args.repeat)
    print(
        f"campbell, 31 speeds x 12 modes: {t_c:.3f} s  (target 2 s: ratio {t_c / 2:.2f}); "
        f"min MAC {res.mac.min():.3f}"
    )
    speeds_u = np.linspace(500, 10000, 200) * RPM
    t_u, _ = _best(lambda: unbalance_response(rig, speeds_u), args.repeat)
    print(f"unbalance response, 200 speeds: {t_u:.3f} s  (target 1 s: ratio {t_u:.2f})")
    crit = [f"{c['rpm']:.0f} rpm {c['whirl']}" for c in res.critical_speeds()]
    print("1X critical speeds:", ", ".join(crit))


if __name__ == "__main__":
    main()
