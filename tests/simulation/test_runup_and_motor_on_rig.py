"""Run-up, coast-down and the PI motor on the built-in MODAROT-like rig (not a toy model).

References, independent of the time integration:

- the Campbell diagram's forward 1X critical speed (eigenvalues) and the steady unbalance
  response (a complex linear solve per speed): a slow run-up or coast-down through the first
  critical shows its 1X peak there, about as tall as the steady Bode peak, and the peak lags
  in the sweep direction (later on a run-up, earlier on a coast-down: Lewis 1932, "Vibration
  during acceleration through a critical speed", Trans. ASME 54);
- energy balance: a speed controller that holds the speed supplies in the mean exactly the
  power the friction dissipates, mean motor torque = friction power / Ω.
"""

from __future__ import annotations

import warnings

import numpy as np
import pytest

from rubsim.analysis.campbell import campbell
from rubsim.analysis.unbalance import unbalance_response
from rubsim.results import derived
from rubsim.simulation.options import RunOptions
from rubsim.simulation.run import simulate
from rubsim.units import RPM, UM, peak_to_pk_pk

SWEEP = (700.0, 1500.0)  # rpm, through the first critical (~1090 rpm)
SWEEP_S = 6.0  # s: 133 rpm/s, slow for this well-damped rotor (it settles in 0.2 s)
#: Stated tolerances of the run-up check: peak speed within 3 % of the Campbell critical,
#: peak height within 5 % of the steady Bode peak.
CRITICAL_TOLERANCE = 0.03
AMPLITUDE_TOLERANCE = 0.05
#: The PI motor holds the set speed: mean within 0.01 rpm, RMS deviation within 0.05 rpm.
PI_MEAN_TOLERANCE_RPM = 0.01
PI_RMS_TOLERANCE_RPM = 0.05


def _quiet_simulate(rig, **options):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # time-step advice and preload warnings
        return simulate(rig, RunOptions(**options))


@pytest.fixture(scope="module")
def sweeps(modarot):
    """(run-up, coast-down) without rub, rotor and speed records only."""
    runs = []
    for speeds in (SWEEP, SWEEP[::-1]):
        runs.append(_quiet_simulate(modarot, duration=SWEEP_S, profile=((0.0, SWEEP_S), speeds),
                                    rub=False, dt=2e-4, record=("rotor", "speed")))
    return runs


def _peak(run, axis):
    track = derived.tracked_1x(run, "seal", axis, revs_per_block=4)
    amplitude = peak_to_pk_pk(np.abs(track.vectors[:, 0]))  # m
    i = int(np.argmax(amplitude))
    return float(track.speed_rpm[i]), float(amplitude[i])


def test_runup_and_coastdown_peak_at_the_campbell_critical(modarot, sweeps):
    camp = campbell(modarot, np.linspace(900.0, 1300.0, 21) * RPM, n_modes=8)
    forward = [c["rpm"] for c in camp.critical_speeds() if c["whirl"] == "forward"]
    critical = min(forward, key=lambda rpm: abs(rpm - 1090.0))
    response = unbalance_response(modarot, np.linspace(900.0, 1300.0, 201) * RPM)
    runup, coastdown = sweeps
    for axis in ("x", "y"):
        steady = response.amplitude("seal", axis, "pk-pk") * UM  # µm -> m
        up_rpm, up_amp = _peak(runup, axis)
        down_rpm, down_amp = _peak(coastdown, axis)
        assert up_rpm == pytest.approx(critical, rel=CRITICAL_TOLERANCE), axis
        assert down_rpm == pytest.approx(critical, rel=CRITICAL_TOLERANCE), axis
        for amp in (up_amp, down_amp):
            assert amp == pytest.approx(steady.max(), rel=AMPLITUDE_TOLERANCE), axis
        assert up_rpm > down_rpm, f"{axis}: the peak lags in the sweep direction"


def test_runup_speed_follows_the_profile(sweeps):
    """The recorded speed is the commanded ramp (the PI-free balance motor, no rub)."""
    runup, _ = sweeps
    ds = runup.dataset
    ramp = np.interp(ds["time"].values, (0.0, SWEEP_S), SWEEP)
    np.testing.assert_allclose(ds["drive_speed"].values / RPM, ramp, atol=0.05)


def _rub_run(rig, bandwidth_hz):
    """Continuous rub: the seal preloaded by 20 µm, μ = 0.5 (0.04 N m of friction torque)."""
    return _quiet_simulate(rig, duration=3.0, speed_rpm=700.0, motor="pi",
                           motor_bandwidth_hz=bandwidth_hz, clearance=-20e-6, friction=0.5)


def test_pi_motor_holds_the_set_speed_under_rub_torque(modarot):
    run = _rub_run(modarot, 2.0)
    ds = run.after(1.0)
    assert ds["in_contact"].values.mean() > 0.99  # the rub torque acts all the time
    speed = ds["drive_speed"].values / RPM
    assert abs(speed.mean() - 700.0) < PI_MEAN_TOLERANCE_RPM
    assert np.sqrt(np.mean((speed - 700.0) ** 2)) < PI_RMS_TOLERANCE_RPM
    # energy balance: the motor supplies what friction dissipates
    t, energy = ds["time"].values, ds["friction_energy"].values
    friction_torque = (energy[-1] - energy[0]) / (t[-1] - t[0]) / (700.0 * RPM)
    assert friction_torque > 0.01
    assert ds["motor_torque"].values.mean() == pytest.approx(friction_torque, rel=0.02)


def test_a_slow_pi_motor_misses_the_tolerance(modarot):
    """The speed check can fail: a 0.2 Hz controller lags the friction torque by ~0.2 rpm."""
    speed = _rub_run(modarot, 0.2).after(1.0)["drive_speed"].values / RPM
    assert abs(speed.mean() - 700.0) > PI_MEAN_TOLERANCE_RPM
