"""What the study shares between its runs, and how it splits them among workers.

Reference: issue 9 (the study's fixed cost): the no-rub baseline of a speed is run once for
both contact schemes, which is only honest if the scheme changes nothing without contact.
"""

from __future__ import annotations

import warnings

import numpy as np

from rubsim.config.loader import load_rig
from rubsim.simulation.options import RunOptions
from rubsim.simulation.run import simulate
from rubsim.study.paper import speed_jobs


def _run(rub: bool, scheme: str):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return simulate(load_rig("two_disk"), RunOptions(duration=0.3, speed_rpm=3500, rub=rub,
                                                        settle=0.1, contact_scheme=scheme))


def test_no_rub_run_does_not_depend_on_the_contact_scheme():
    """Without rub the implicit and explicit schemes give bit-identical records (so one
    baseline serves both); with rub they differ (the comparison can fail)."""
    a, b = _run(False, "implicit"), _run(False, "explicit")
    for name in a.dataset.data_vars:
        assert np.array_equal(a.dataset[name].values, b.dataset[name].values), name
    c, d = _run(True, "implicit"), _run(True, "explicit")
    assert c.dataset["normal_force"].values.max() > 0
    assert not np.array_equal(c.dataset["normal_force"].values,
                              d.dataset["normal_force"].values)


def test_speed_jobs_share_baselines_and_balance_two_workers():
    """3 speeds x 2 schemes on 2 workers: two whole speeds (baseline + 2 rub runs each) and
    the third split per scheme, its baseline saved once; every (speed, scheme) exactly once."""
    jobs = speed_jobs((700.0, 1090.0, 1500.0), ("implicit", "explicit"), 2)
    runs = [1 + len(schemes) for _, schemes, _ in jobs]
    assert runs == [3, 3, 2, 2]
    pairs = [(s, sc) for s, schemes, _ in jobs for sc in schemes]
    assert sorted(pairs) == sorted((s, sc) for s in (700.0, 1090.0, 1500.0)
                                   for sc in ("implicit", "explicit"))
    saved = [s for s, _, save in jobs if save]
    assert sorted(saved) == [700.0, 1090.0, 1500.0]
    assert speed_jobs((700.0, 1090.0), ("implicit", "explicit"), 2) == [
        (700.0, ("implicit", "explicit"), True), (1090.0, ("implicit", "explicit"), True)]
    assert len(speed_jobs((700.0, 1090.0, 1500.0), ("implicit",), 2)) == 3


def test_baseline_measured_once_judges_as_measured_each_time():
    """The study measures a baseline once for both schemes: the symptom table with those
    values is the table measured afresh (and a wrong baseline's values change it)."""
    from rubsim.report.symptoms import measure_values, symptom_table

    rub, base = _run(True, "implicit"), _run(False, "implicit")
    table = lambda **kw: [repr(s) for s in symptom_table(rub, base, 0.1, **kw)]  # NaN-safe
    assert table(baseline_values=measure_values(base, 0.1)) == table()
    assert table(baseline_values=measure_values(rub, 0.1)) != table()
