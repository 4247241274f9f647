"""The checks behind the paper's findings, on synthetic records with known content.

References: the synthetic runs of tests/report (three contacts per rubbing arc once per
revolution, 2X and 3X added by rub, housing ringing at 25.41 / 43.01 Hz, torsion ringing at
132.48 Hz), whose content is known by construction; closed-form settling of an exponential
approach, t = tau ln(A / band); the frequency response of a damped oscillator for the
torsional resonance added to a harmonic comb.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import xarray as xr
from synthetic import SETTLE, make_result

from rubsim.report import mode_excitation as mex
from rubsim.report import symptoms as sym
from rubsim.signal.spectrum import amplitude_spectrum
from rubsim.simulation.results import SimulationResult
from rubsim.study import findings as fnd
from rubsim.study.paper import ratio_entry


@pytest.fixture(scope="module")
def runs():
    return make_result(rub=True), make_result(rub=False)


@pytest.fixture(scope="module")
def table(runs):
    rub, base = runs
    return fnd.symptom_index(sym.symptom_table(rub, base, SETTLE, torsional_hz=[132.48]))


def test_intermittent_contact_three_per_arc(runs):
    """Three contacts per rubbing arc, constant peak: the 700 rpm finding holds."""
    rub, _ = runs
    f = fnd.check_intermittent(rub, 700.0, SETTLE)
    assert f.held, f.evidence
    assert "3.00 contacts per arc" in f.evidence or "2.9" in f.evidence
    assert f.figures == ("contact_force_700rpm.png", "peak_force_700rpm.png")


def test_new_harmonics_found_and_absent_in_self_comparison(runs, table):
    """2X and 3X added by rub are found; a run compared with itself adds nothing."""
    _, base = runs
    assert fnd.check_new_harmonics(table, 700.0, station="bearing2").held
    itself = fnd.symptom_index(sym.symptom_table(base, base, SETTLE))
    assert not fnd.check_new_harmonics(itself, 700.0, station="bearing2").held


def test_orbit_shrinks(table):
    """The synthetic rub orbits are 20 % smaller: shrink holds below the critical, grow does
    not hold above it."""
    assert fnd.check_orbit_change(table, 700.0, 1090.0, ["bearing1"]).held
    assert not fnd.check_orbit_change(table, 1500.0, 1090.0, ["bearing1"]).held


def test_continuous_fails_for_three_contacts_per_arc(runs):
    """Three bounces per revolution are not 'continuous once per revolution'."""
    rub, _ = runs
    assert not fnd.check_continuous(rub, 1090.0, SETTLE).held


def test_force_ratio_finding_can_fail():
    assert fnd.check_force_ratio(0.05, 10.0, 200.0, 700.0).held
    low = fnd.check_force_ratio(0.0026, 0.5, 190.0, 700.0)
    assert not low.held and low.why_not == "ratio 0.0026"
    assert fnd.check_force_ratio(0.05, 10.0, 200.0, 700.0).why_not == ""
    assert not fnd.check_force_ratio(math.nan, 0.0, 190.0, 700.0).held


def test_ratio_entry_flags_misfits():
    """A ratio outside ×2 is a misfit, inside ×1.5 on target; no paper value, no ratio."""
    assert ratio_entry(0.1415, 0.047)["within_2x"] is False  # 0.33×, issue 8's 700 rpm case
    e = ratio_entry(1.0, 1.7)
    assert e["ratio"] == pytest.approx(1.7) and e["within_2x"] and not e["within_1_5x"]
    assert ratio_entry(2.0, 1.5)["within_1_5x"]
    assert ratio_entry(None, 1.0)["ratio"] is None


# -- one symptom engine ----------------------------------------------------------------------
def test_study_and_report_agree_on_one_pair(runs, table):
    """Every finding that is also a symptom is held exactly when the report's symptoms say
    present (same detectors, same thresholds), here on a pair where they are present and on
    a self-comparison where they are absent."""
    rub, base = runs
    for run, ref in ((rub, base), (base, base)):
        idx = fnd.symptom_index(sym.symptom_table(run, ref, SETTLE, torsional_hz=[132.48]))
        report = fnd.symptom_index(sym.symptom_table(run, ref, SETTLE, torsional_hz=[132.48]))
        lines = [report[f"ratio_{k}_{a}_bearing2"].present for k in ("2x", "3x") for a in "xy"]
        assert fnd.check_new_harmonics(idx, 700.0).held == all(lines)
        hf = [report[f"hf_rms_{a}_bearing2"].present for a in "xy"]
        assert fnd.check_high_frequency(idx, 700.0).held == any(hf)
        orbit = [report[f"orbit_pp_{a}_bearing1"].present for a in "xy"]
        assert fnd.check_orbit_change(idx, 700.0, 1090.0, ["bearing1"]).held <= all(orbit)
    # and the verdicts differ between the two pairs, so the agreement is not vacuous
    assert fnd.check_new_harmonics(table, 700.0).held
    assert not fnd.check_high_frequency(
        fnd.symptom_index(sym.symptom_table(base, base, SETTLE)), 700.0).held


def test_report_writer_uses_the_same_table(runs):
    """`rubsim report`'s JSON marks 2X present iff the study's symptom rows do."""
    from rubsim.report.writer import report_json

    rub, base = runs
    data = report_json(rub, base, SETTLE)["symptoms"]
    idx = fnd.symptom_index(sym.symptom_table(rub, base, SETTLE))
    for key in ("ratio_2x_x_bearing2", "ratio_3x_y_bearing2", "hf_rms_x_bearing2",
                "torsion_rms_seal", "housing_disp_rms_x_housing"):
        assert data[key]["present"] == idx[key].present


def test_torsional_mode_one_excited_in_the_synthetic_rub(table, runs):
    """The 132.48 Hz ringing is found by the shared detector; the baseline has none."""
    assert table["torsional_mode_1_seal"].present, table["torsional_mode_1_seal"].detail
    f = fnd.check_torsional_modes(table, 700.0, "seal", [132.48], [132.48])
    assert not f.held  # only one of the three modes given: "first three" cannot hold
    base = runs[1]
    flat = fnd.symptom_index(sym.symptom_table(base, None, SETTLE, torsional_hz=[132.48]))
    assert not flat["torsional_mode_1_seal"].present


# -- the torsional detector on combs ---------------------------------------------------------
FS, SPEED_HZ, T = 10_000.0, 700.0 / 60.0, 6.0
MODES = (132.48, 540.4, 1130.6)


def _comb(gain=lambda f: 1.0, seed=3) -> np.ndarray:
    """Harmonics n·1X with amplitudes 1/n (times ``gain(f)``) and random phases, whole revs."""
    rng = np.random.default_rng(seed)
    revs = math.floor(T * SPEED_HZ)
    t = np.arange(round(revs / SPEED_HZ * FS)) / FS
    x = np.zeros_like(t)
    for n in range(1, int(0.45 * FS / SPEED_HZ)):
        f = n * SPEED_HZ
        x += gain(f) / n * np.cos(2 * np.pi * f * t + rng.uniform(0, 2 * np.pi))
    return x


def _resonance(f0: float, zeta: float = 0.01):
    return lambda f: 1.0 / abs(1 - (f / f0) ** 2 + 2j * zeta * f / f0)


def test_pure_harmonic_comb_excites_no_mode():
    """A rub-like comb without resonances: no torsional mode is 'excited' (the old ±4 %
    line-over-median check called this 134245×)."""
    spec = amplitude_spectrum(_comb(), FS, "hann")
    for f in MODES:
        ex = mex.mode_excitation(spec, f, SPEED_HZ)
        assert not ex.excited, ex.describe()


@pytest.mark.parametrize("f0", MODES)
def test_resonance_lifting_the_comb_is_found(f0):
    """The same comb through a mode damped 1 %: the harmonics near it rise, it is excited;
    the other modes stay unexcited."""
    spec = amplitude_spectrum(_comb(_resonance(f0)), FS, "hann")
    assert mex.mode_excitation(spec, f0, SPEED_HZ).excited
    for f in MODES:
        if f != f0:
            assert not mex.mode_excitation(spec, f, SPEED_HZ).excited


def test_free_ringing_between_harmonics_is_found():
    """Decaying 132.48 Hz ringing (damped 1 %) struck at irregular times (intermittent contacts) shows
    between the harmonics, far above the comb's inter-harmonic floor."""
    rng = np.random.default_rng(5)
    x = _comb()
    t = np.arange(x.size) / FS
    ring = np.zeros_like(x)
    for t0 in np.sort(rng.uniform(0, t[-1], 40)):
        on = t >= t0
        ring[on] += np.exp(-0.01 * 2 * np.pi * MODES[0] * (t[on] - t0)) * np.sin(
            2 * np.pi * MODES[0] * (t[on] - t0))
    spec = amplitude_spectrum(x + 1e-2 * ring, FS, "hann")
    ex = mex.mode_excitation(spec, MODES[0], SPEED_HZ)
    assert ex.inter_ratio >= mex.MODE_EXCITED_FACTOR and ex.excited, ex.describe()
    assert not mex.mode_excitation(amplitude_spectrum(x, FS, "hann"), MODES[0],
                                   SPEED_HZ).excited



def test_one_forced_harmonic_over_round_off_is_no_hump():
    """1X plus one clean 5X line, every other harmonic at round-off: the 5X line is forced,
    not a resonance lifting the comb (the hump's median has the -80 dB floor, like the
    inter-harmonic one; without it the ratio read 1e14)."""
    t = np.arange(int(24 * FS / SPEED_HZ)) / FS
    x = np.cos(2 * np.pi * SPEED_HZ * t) + 0.01 * np.cos(2 * np.pi * 5 * SPEED_HZ * t)
    f_mode = 5 * SPEED_HZ
    ex = mex.mode_excitation(amplitude_spectrum(x, FS, "hann"), f_mode, SPEED_HZ)
    assert not ex.excited, ex.describe()

# -- settling --------------------------------------------------------------------------------
def _contact_record(level, duration: float, speed_hz: float = 18.0, fs: float = 1000.0):
    """One broad contact mid-revolution (θ = π) whose peak follows ``level(t)``."""
    t = np.arange(round(duration * fs)) / fs
    angle = 2 * np.pi * speed_hz * t
    force = level(t) * np.maximum(0.0, -np.cos(angle))
    ds = xr.Dataset({"normal_force": ("time", force), "shaft_angle": ("time", angle)},
                    coords={"time": t})
    return SimulationResult(ds)


def test_settling_time_of_a_decaying_transient():
    """Peaks approaching a level as 1 + exp(-t/tau) enter ±10 % at t = tau ln 10 (2.30 s),
    to within a revolution."""
    run = _contact_record(lambda t: 1.0 + np.exp(-t), 8.0)
    assert fnd.settling_time(run) == pytest.approx(np.log(10.0), abs=1.5 / 18.0)
    assert f"from t = {fnd.settling_time(run):.2f} s" in fnd.settling(run).describe()


@pytest.mark.parametrize("level", [
    lambda t: 1.0 + 0.3 * t,  # still growing at the end (issue 8's 1090 rpm run)
    lambda t: 1.0 + 0.5 * np.sin(2 * np.pi * 0.3 * t),  # beating, never steady
    lambda t: np.where(t < 7.0, 1.0, 2.0),  # jumps 1 s before the end
    lambda t: 1.0 + 0.02 * t,  # drifts 2 %/s: inside ±10 % of the last second for > 2 s
])
def test_never_settles_gives_none(level):
    run = _contact_record(level, 8.0)
    assert fnd.settling_time(run) is None
    assert fnd.NOT_SETTLED in fnd.settling(run).describe()
    finding = fnd.check_settling(run, 1090.0)
    assert not finding.held and fnd.NOT_SETTLED in finding.evidence
    assert finding.figures == ("peak_force_1090rpm.png",)
    assert finding.why_not == fnd.NOT_SETTLED


def test_partial_last_revolution_is_dropped():
    """A record ending 0.3 revolution into a revolution, before that revolution's contact:
    the partial revolution (peak 0) is left out instead of making the run 'unsettled' or
    'settled from t = 0'."""
    revs = 144
    run = _contact_record(lambda t: 1.0 + np.exp(-t), (revs + 0.3) / 18.0)
    t, peaks = fnd.per_revolution_peaks(run)
    assert t.size == revs and peaks.min() > 0.9
    assert fnd.settling_time(run) == pytest.approx(np.log(10.0), abs=1.5 / 18.0)


def test_no_contact_is_not_settled():
    run = _contact_record(lambda t: 0.0 * t, 4.0)
    assert fnd.settling_time(run) is None
    assert not fnd.check_settling(run, 1090.0).held
