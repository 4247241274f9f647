"""The results data layer: one spectrum path for figures and symptom table, units, JSON, ax=.

The key check: the line a spectrum figure draws at 2X (over its 1X) is the symptom table's
``ratio_2x`` to round-off, and the torsional mode peak in the table is the torsion figure's
largest bin in the mode band — both read the same spectrum of :mod:`rubsim.results.derived`.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from matplotlib.figure import Figure
from synthetic import SETTLE, SPEED_RPM, make_result

from rubsim.jsonable import dumps, to_jsonable
from rubsim.plots import spectra, time_domain
from rubsim.report.mode_excitation import MODE_BAND
from rubsim.report.symptoms import symptom_table
from rubsim.results import derived
from rubsim.results import records as rec
from rubsim.units import RPM, UM, hz_to_rpm, m_to_um, rad_s_to_rpm, rpm_to_hz, rpm_to_rad_s

RUB, BASE = make_result(rub=True), make_result(rub=False)
TORSION_HZ = (132.48,)


def _line(fig: Figure, label: str = "run"):
    (line,) = [ln for ln in fig.axes[0].lines if ln.get_label() == label]
    return np.asarray(line.get_xdata()), np.asarray(line.get_ydata())


def _at(f: np.ndarray, a: np.ndarray, hz: float) -> float:
    """The figure's value at the bin nearest ``hz`` (the table's reading rule)."""
    return float(a[int(round(hz / (f[1] - f[0])))])


@pytest.mark.parametrize("station, axis", [("seal", "x"), ("bearing2", "y")])
def test_spectrum_figure_line_equals_symptom_table(station, axis):
    """100 × (2X / 1X) read off the drawn spectrum is the table's ratio_2x; same for 3X, ½X."""
    table = {s.key: s for s in symptom_table(RUB, BASE, SETTLE)}
    fig = spectra.plot_spectrum(RUB, station, axis, BASE, SETTLE, log=False)
    f, a = _line(fig)
    speed = rec.mean_speed_hz(RUB, SETTLE)
    one = _at(f, a, speed)
    for order, name in ((2.0, "2x"), (3.0, "3x"), (0.5, "half_x")):
        drawn = 100.0 * _at(f, a, order * speed) / one
        assert drawn == pytest.approx(table[f"ratio_{name}_{axis}_{station}"].value, rel=1e-12)
    # and the known content of the synthetic run: 2X is 15 % of 1X at the seal, x
    if (station, axis) == ("seal", "x"):
        assert 100.0 * _at(f, a, 2 * speed) / one == pytest.approx(15.0, abs=0.3)


def test_torsion_figure_peak_equals_the_mode_symptom():
    """The torsional-mode symptom's peak (µrad) is the torsion figure's largest bin near it."""
    table = {s.key: s for s in symptom_table(RUB, BASE, SETTLE, torsional_hz=TORSION_HZ)}
    mode = table["torsional_mode_1_seal"]
    fig = spectra.plot_torsion_spectrum(RUB, "seal", None, SETTLE, fmax=400.0, log=False)
    f, a = _line(fig)
    half = max(MODE_BAND * TORSION_HZ[0], 0.5 * rec.mean_speed_hz(RUB, SETTLE))
    band = np.abs(f - TORSION_HZ[0]) <= half  # the detector's band (symptoms.MODE_BAND)
    assert mode.value == pytest.approx(a[band].max(), rel=1e-12)


def test_a_different_spectrum_path_would_not_match():
    """The equality above is not automatic: whole revolutions (not whole 6-rev blocks) with a
    flat-top window give another 2X / 1X ratio (it differs by more than 1e-6 relative)."""
    from rubsim.signal.spectrum import amplitude_spectrum, peak_at

    x = rec.lateral_um(RUB, "seal", "x", SETTLE)
    keep = derived.whole_revolutions(rec.shaft_angle_rad(RUB, SETTLE), 1)
    other = amplitude_spectrum(x[keep], RUB.sample_rate, "flattop")
    speed = rec.mean_speed_hz(RUB, SETTLE)
    ratio = 100 * peak_at(other, 2 * speed).amplitude / peak_at(other, speed).amplitude
    table = {s.key: s for s in symptom_table(RUB, None, SETTLE)}
    assert abs(ratio / table["ratio_2x_x_seal"].value - 1.0) > 1e-6


def test_lines_of_a_runup_are_order_tracked():
    """700 -> 900 rpm over the record: the lines leave their bins (the spectrum would read 2X
    low and invent ½X), so the table's lines follow the shaft angle and stay exact."""
    run_up = make_result(rub=True, ramp_rpm=200.0)
    assert derived.lines_on_bins(RUB, SETTLE, 4.0)
    assert not derived.lines_on_bins(run_up, SETTLE, 4.0)
    table = {s.key: s for s in symptom_table(run_up, None, SETTLE)}
    assert table["ratio_2x_x_seal"].value == pytest.approx(15.0, abs=0.3)
    assert table["ratio_half_x_x_seal"].value < 0.05
    smeared = derived.line_amplitudes(derived.lateral_spectrum(run_up, "seal", "x", SETTLE),
                                      rec.mean_speed_hz(run_up, SETTLE), (1.0, 2.0))
    assert 100 * smeared[1] / smeared[0] < 14.0  # what reading the spectrum would give


def test_sub_harmonics_fall_on_bins_over_six_revolution_blocks():
    """⅓X and ½X lines of a pure record are read exactly over whole 6-revolution blocks; over
    13 revolutions (½X off-bin) the Hann window would read ½X up to 15 % low."""
    from rubsim.signal.spectrum import amplitude_spectrum

    fs, f1 = 2000.0, 10.0
    t = np.arange(int(13.5 / f1 * fs)) / fs  # 13.5 revolutions
    theta = 2 * np.pi * f1 * t
    x = 1.0 * np.cos(theta) + 0.2 * np.cos(0.5 * theta) + 0.1 * np.cos(theta / 3)
    keep = derived.whole_revolutions(theta, derived.SPECTRUM_BLOCK_REVS)
    assert (theta[keep][-1] - theta[0]) / (2 * np.pi) == pytest.approx(12.0, abs=0.01)
    spec = amplitude_spectrum(x[keep], fs, "hann")
    amps = derived.line_amplitudes(spec, f1, (1.0, 0.5, 1 / 3))
    np.testing.assert_allclose(amps, [1.0, 0.2, 0.1], rtol=1e-9)
    thirteen = derived.whole_revolutions(theta, 1)
    off = derived.line_amplitudes(amplitude_spectrum(x[thirteen], fs, "hann"), f1, (0.5,))
    assert off[0] < 0.19  # scalloping: the reason for the 6-revolution blocks


def test_plots_draw_on_a_given_axes():
    """With ``ax=`` a plot draws there and returns that figure; without, it makes its own."""
    fig = Figure()
    axes = fig.subplots(1, 3)
    assert spectra.plot_spectrum(RUB, "seal", "x", ax=axes[0]) is fig
    assert time_domain.plot_orbit(RUB, "seal", BASE, SETTLE, ax=axes[1]) is fig
    assert spectra.plot_waterfall(RUB, "seal", "x", SETTLE, ax=axes[2]) is fig
    assert all(a.lines for a in axes)
    assert len(fig.axes) == 3
    assert spectra.plot_spectrum(RUB, "seal", "x") is not fig


def test_result_plot_shortcuts():
    """``run.plot.orbit("seal")`` is plot_orbit of the run, keyword arguments passed on."""
    fig = RUB.plot.orbit("seal", baseline=BASE, settle=SETTLE)
    ref = time_domain.plot_orbit(RUB, "seal", BASE, SETTLE)
    np.testing.assert_array_equal(fig.axes[0].lines[0].get_xydata(),
                                  ref.axes[0].lines[0].get_xydata())
    assert isinstance(RUB.plot.spectrum("seal", "y", settle=SETTLE), Figure)
    assert isinstance(RUB.plot.speed_spectrum(settle=SETTLE), Figure)


def test_units_are_one_definition_each():
    """One rpm is 2π/60 rad/s; every conversion is its inverse's inverse."""
    assert RPM == pytest.approx(2 * math.pi / 60)
    assert rpm_to_rad_s(60.0) == pytest.approx(2 * math.pi)
    assert rad_s_to_rpm(rpm_to_rad_s(1090.0)) == pytest.approx(1090.0)
    assert hz_to_rpm(rpm_to_hz(700.0)) == pytest.approx(700.0)
    assert m_to_um(3.0 * UM) == pytest.approx(3.0)
    np.testing.assert_allclose(rad_s_to_rpm(np.array([0.0, math.pi])), [0.0, 30.0])
    assert hz_to_rpm(rec.mean_speed_hz(BASE, SETTLE)) == pytest.approx(SPEED_RPM, rel=1e-9)


def test_modal_and_campbell_report_rpm_not_rad_s(two_disk):
    """analysis/modal's RPM meant rad/s -> rpm while the others meant rpm -> rad/s; now the
    one constant is used the same way everywhere: 1000 rpm in gives 1000 rpm out."""
    from rubsim.analysis.campbell import campbell
    from rubsim.analysis.modal import modal

    assert modal(two_disk, 1000 * RPM, n_modes=4).to_dict()["speed_rpm"] == pytest.approx(1000)
    camp = campbell(two_disk, np.array([800.0, 1000.0]) * RPM, n_modes=4)
    np.testing.assert_allclose(camp.speeds_rpm, [800.0, 1000.0])


def test_json_helper_is_strict():
    """NaN and inf become null, numpy becomes Python, tuples lists; the text is strict JSON."""
    data = {"a": np.float32(1.5), "b": (np.int64(2), math.nan), "c": np.array([1.0, np.inf]),
            3: {"µm": -math.inf}}
    clean = to_jsonable(data)
    assert clean == {"a": 1.5, "b": [2, None], "c": [1.0, None], "3": {"µm": None}}
    assert json.loads(dumps(data)) == clean
    with pytest.raises(ValueError):
        json.dumps({"x": math.nan}, allow_nan=False)  # what the helper protects against


SHORTCUTS = {
    "orbit": lambda p: p.orbit("seal", settle=SETTLE),
    "waveform": lambda p: p.waveform("torsion", station="seal"),
    "contact_force": lambda p: p.contact_force(settle=SETTLE),
    "speed": lambda p: p.speed(),
    "spectrum": lambda p: p.spectrum("seal", "x", settle=SETTLE),
    "full_spectrum": lambda p: p.full_spectrum("seal", settle=SETTLE),
    "waterfall": lambda p: p.waterfall("seal", "x", settle=SETTLE),
    "housing_spectrum": lambda p: p.housing_spectrum("y", settle=SETTLE),
    "torsion_spectrum": lambda p: p.torsion_spectrum("seal", settle=SETTLE),
    "speed_spectrum": lambda p: p.speed_spectrum(settle=SETTLE),
    "contact_force_spectrum": lambda p: p.contact_force_spectrum(settle=SETTLE),
    "tracked_bode": lambda p: p.tracked_bode("seal"),
    "peak_force": lambda p: p.peak_force(settle=SETTLE),
}


@pytest.mark.parametrize("name", sorted(SHORTCUTS))
def test_every_run_shortcut_draws(name):
    fig = SHORTCUTS[name](RUB.plot)
    assert isinstance(fig, Figure) and any(ax.lines or ax.collections for ax in fig.axes)


def test_linear_result_shortcuts(two_disk):
    from rubsim.analysis.campbell import campbell
    from rubsim.analysis.modal import modal
    from rubsim.analysis.unbalance import unbalance_response

    speeds = np.linspace(800.0, 1200.0, 5) * RPM
    assert isinstance(campbell(two_disk, speeds, n_modes=4).plot(), Figure)
    response = unbalance_response(two_disk, speeds)
    assert len(response.plot("seal").axes) == 2
    assert isinstance(response.plot.polar("seal"), Figure)
    assert isinstance(modal(two_disk, 1000 * RPM, n_modes=4).plot(0, two_disk), Figure)
