"""Parameter sweeps of rub simulations on dask.distributed: regime maps, bifurcation diagrams.

``from rubsim.sweep import sweep`` runs a sweep and returns one :class:`xarray.Dataset`
(:mod:`rubsim.sweep.engine`); :func:`open_sweep` reads a finished or half-finished store.
Parameters and designs: :mod:`rubsim.sweep.params`; per-point values:
:mod:`rubsim.sweep.point`; regimes: :mod:`rubsim.sweep.regimes`; figures:
:mod:`rubsim.sweep.figures`. See docs/sweep.md.
"""

from rubsim.sweep.engine import SweepPlan, SweepStats, execute, plan_sweep, sweep
from rubsim.sweep.store import open_sweep

__all__ = ["SweepPlan", "SweepStats", "execute", "open_sweep", "plan_sweep", "sweep"]
