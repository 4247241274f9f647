"""The synthetic SimulationResults of tests/synthetic.py follow rubsim/simulation/results.py."""

from __future__ import annotations

from synthetic import FS, HOUSING_DOFS, SPEED_RPM, STATIONS, make_result

from rubsim.simulation.results import SimulationResult


def test_synthetic_layout_matches_results_module(tmp_path):
    """The fixture has the documented coords, variables and attributes and round-trips."""
    run = make_result(rub=True)
    again = SimulationResult.load(run.save(tmp_path / "run.nc"))
    ds = again.dataset
    assert again.stations == list(STATIONS)
    assert ds["rotor_displacement"].dims == ("station", "axis", "time")
    assert ds["housing"].dims == ("housing_dof", "time")
    assert list(ds["housing_dof"].values) == list(HOUSING_DOFS)
    assert again.options["speed_rpm"] == SPEED_RPM
    assert again.counters["steps"] == ds.sizes["time"]
    assert ds.attrs["contact_station"] == "seal"
    assert again.sample_rate == FS


def test_synthetic_rub_touches_and_baseline_does_not():
    rub, base = make_result(rub=True), make_result(rub=False)
    assert rub.dataset["in_contact"].values.any()
    assert not base.dataset["in_contact"].values.any()
    assert not base.dataset["torsion"].values.any()
