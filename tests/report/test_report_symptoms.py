"""The rub symptom table on synthetic runs (tests/synthetic.py).

The rub run carries 15 % 2X and 8 % 3X in x (17 % and 8.6 % in y), orbits 20 % smaller,
three contacts per rubbing arc once per revolution, and housing/torsional ringing; the
baseline is pure 1X. Symptoms must show exactly what was put in, and nothing when a run is
compared with itself.
"""

from __future__ import annotations

import dataclasses
import math

import pytest
from synthetic import SETTLE, STATIONS, make_result

from rubsim.report.symptoms import (
    HARMONIC_ABSOLUTE_PERCENT,
    NEEDS_BASELINE,
    Symptom,
    describe,
    symptom_table,
)
from rubsim.simulation.results import SimulationResult


@pytest.fixture(scope="module")
def rub():
    return make_result(rub=True)


@pytest.fixture(scope="module")
def baseline():
    return make_result(rub=False)


@pytest.fixture(scope="module")
def table(rub, baseline):
    return {s.key: s for s in symptom_table(rub, baseline, SETTLE)}


def _scaled(result: SimulationResult, factor: float) -> SimulationResult:
    """The same run with every orbit scaled by ``factor`` (harmonic ratios unchanged)."""
    ds = result.dataset.copy(deep=True)
    ds["rotor_displacement"] = ds["rotor_displacement"] * factor
    return SimulationResult(ds)


def test_keys_are_unique(rub, baseline):
    symptoms = symptom_table(rub, baseline, SETTLE)
    assert len({s.key for s in symptoms}) == len(symptoms)


@pytest.mark.parametrize("station", STATIONS)
@pytest.mark.parametrize("axis", ["x", "y"])
def test_rub_shows_2x_3x_and_smaller_orbits(table, station, axis):
    for order in ("2x", "3x"):
        s = table[f"ratio_{order}_{axis}_{station}"]
        assert s.present, s
        assert s.unit == "% of 1X"
    assert table["ratio_2x_x_" + station].value == pytest.approx(15.0, abs=0.3)
    assert table["ratio_3x_y_" + station].value == pytest.approx(100 * 0.06 / 0.7, abs=0.3)
    pp = table[f"orbit_pp_{axis}_{station}"]
    assert pp.present and pp.value < pp.baseline


@pytest.mark.parametrize("station", STATIONS)
def test_rub_shows_no_4x_or_subharmonics(table, station):
    for name in ("ratio_4x", "ratio_half_x", "ratio_third_x"):
        for axis in ("x", "y"):
            s = table[f"{name}_{axis}_{station}"]
            assert not s.present, s
            assert s.value < 0.5


def test_rub_shows_contact_housing_torsion_and_noise(table):
    contact = {k: s for k, s in table.items() if k.startswith("contact")}
    assert set(contact) == {
        "contact_fraction_seal",
        "contact_events_per_rev_seal",
        "contacts_per_arc_seal",
        "contact_peak_force_seal",
    }
    assert all(s.present for s in contact.values())
    assert table["contact_events_per_rev_seal"].value == pytest.approx(3.0, abs=0.3)
    assert table["contacts_per_arc_seal"].value == pytest.approx(3.0, abs=0.2)  # a cut arc
    assert table["contact_peak_force_seal"].value == pytest.approx(60.0, rel=0.02)
    for key in (
        "housing_disp_rms_x_housing",
        "housing_acc_rms_y_housing",
        "torsion_rms_seal",
        "speed_ripple_rms_drive",
        "hf_rms_x_seal",
    ):
        assert table[key].present, table[key]


@pytest.mark.parametrize("which", ["rub", "baseline"])
def test_self_comparison_shows_no_symptom(which, rub, baseline):
    run = rub if which == "rub" else baseline
    present = [s for s in symptom_table(run, run, SETTLE) if s.present]
    assert present == []


def test_baseline_without_contact_has_no_contact_rows(baseline):
    assert not [s for s in symptom_table(baseline, None, SETTLE) if "contact" in s.name]


def test_without_baseline_only_absolute_criteria(rub):
    table = {s.key: s for s in symptom_table(rub, None, SETTLE)}
    assert all(s.baseline is None for s in table.values())
    assert table["ratio_2x_x_seal"].present  # 15 % > 10 %
    assert table["ratio_3x_x_seal"].value < HARMONIC_ABSOLUTE_PERCENT
    assert not table["ratio_3x_x_seal"].present
    assert table["contact_fraction_seal"].present
    for key in (
        "orbit_pp_x_seal",
        "hf_rms_x_seal",
        "housing_vel_rms_x_housing",
        "torsion_rms_seal",
        "speed_ripple_rms_drive",
    ):
        assert not table[key].present
        assert NEEDS_BASELINE in table[key].detail


def test_orbit_change_threshold(baseline):
    """A 3 % larger orbit is within the 5 % threshold, 10 % is not; ratios stay absent."""
    small = {s.key: s for s in symptom_table(_scaled(baseline, 1.03), baseline, SETTLE)}
    large = {s.key: s for s in symptom_table(_scaled(baseline, 1.10), baseline, SETTLE)}
    assert not small["orbit_pp_x_seal"].present
    assert large["orbit_pp_x_seal"].present
    assert large["orbit_pp_y_bearing1"].value == pytest.approx(
        1.10 * large["orbit_pp_y_bearing1"].baseline
    )
    assert not any(s.present for s in large.values() if s.name.startswith("ratio_"))


def test_symptom_is_frozen_and_described(table):
    s = table["ratio_half_x_y_seal"]
    assert isinstance(s, Symptom)
    with pytest.raises(dataclasses.FrozenInstanceError):
        s.present = True  # type: ignore[misc]
    assert describe(s) == "½X / 1X, y"
    assert describe(table["housing_acc_rms_x_housing"]) == "housing acceleration RMS, x"
    assert math.isnan(table["contacts_per_arc_seal"].baseline)
