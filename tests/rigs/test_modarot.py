"""The built-in MODAROT-like rig reproduces what the seed paper publishes.

Reference: Bachschmid, Pennacchi et al., "Theoretical model results of rub in real rotating
machinery" (seed paper): torsional natural frequencies 132.48, 545.64, 1180.63 Hz; housing
damped natural frequencies 25.41, 43.01, 51.41, 70.73 (twice), 74.22 Hz; first lateral
critical about 1090 rpm from the vertical response (high amplification), H and V split by the
bearing anisotropy (Fig. 3, unbalance response at the rub node); unbalance 1e-4 kg m at node
15 (disk 2); rub at node 19; mu = 0.3. See docs/modarot.md.
"""

from __future__ import annotations

import math
import tomllib
from importlib import resources

import numpy as np
import pytest

from rubsim.analysis.static import support_reactions
from rubsim.calibrate import mode_frequencies
from rubsim.config.loader import build_rig, load_rig, parse_rig
from rubsim.units import RPM

TORSIONAL_HZ = (132.48, 545.64, 1180.63)
HOUSING_HZ = (25.41, 43.01, 51.41, 70.73, 70.73, 74.22)


@pytest.fixture(scope="module")
def rig():
    return load_rig("modarot")


@pytest.fixture(scope="module")
def freqs(rig):
    return mode_frequencies(rig, 1090 * RPM)


@pytest.fixture(scope="module")
def bode(rig):
    from rubsim.analysis.unbalance import unbalance_response

    speeds = np.arange(900.0, 1250.0, 2.0) * RPM
    seal = [rig.dofs.rotor("seal", d) for d in ("x", "y")]
    return unbalance_response(rig, speeds, dofs=seal)


def test_stations_published_nodes(rig):
    """Node 15 is disk 2 with the 1e-4 kg m unbalance, node 19 the seal, node 1 the drive."""
    one_based = {k: v + 1 for k, v in rig.labels.items()}
    assert one_based["drive"] == 1
    assert one_based["disk2"] == 15
    assert one_based["seal"] == 19
    assert {"bearing1", "bearing2", "disk1"} <= set(one_based)
    assert rig.dofs.n_nodes == 23 and rig.dofs.n_pedestals == 0 and rig.dofs.has_housing
    (u,) = rig.unbalances
    assert u.node + 1 == 15 and u.me == pytest.approx(1e-4)
    assert rig.contact.node + 1 == 19
    assert [d.node + 1 for d in rig.disks] == [1, 2, 11, 15]
    assert [b.node + 1 for b in rig.bearings] == [3, 22]


def test_torsional_frequencies_within_one_percent(freqs):
    """First three non-rigid torsional natural frequencies (paper: 132.48, 545.64, 1180.63)."""
    assert freqs["torsional"][:3] == pytest.approx(TORSIONAL_HZ, rel=0.01)
    assert freqs["torsional"][3] > 1.1 * TORSIONAL_HZ[2]  # the fourth is well separated


def test_torsion_is_free_at_the_drive(rig):
    """Nothing holds torsion: the rotor has a rigid-body rotation (the motor drives node 1)."""
    from rubsim.assembly import assemble

    s = assemble(rig, 700 * RPM)
    rz = s.dofs.rotor_dofs("rz")
    K = s.K.toarray()[np.ix_(rz, rz)]
    assert np.abs(K @ np.ones(len(rz))).max() < 1e-6 * np.abs(K).max()
    assert rig.disks[0].node == 0 and rig.disks[0].Ip > 5 * rig.disks[2].Ip  # motor inertia


def test_housing_damped_frequencies_within_half_percent(freqs):
    """Housing damped natural frequencies, not in contact (paper: 25.41 ... 74.22 Hz)."""
    assert freqs["housing"] == pytest.approx(sorted(HOUSING_HZ), rel=0.005)


def test_first_lateral_critical_near_1090_rpm_vertical(freqs, bode, rig):
    """The vertical bending mode is at 1090 rpm (damped natural frequency = spin speed) and the
    unbalance response at the seal peaks there, higher vertically than horizontally; the
    horizontal bending mode lies 5 % lower (anisotropic oil films, the paper's Fig. 3 split).
    The free seal orbit at the critical is one a laboratory rig can have: tens of um."""
    from rubsim.analysis.modal import modal

    assert freqs["lateral"][1] * 60 == pytest.approx(1090, rel=1e-4)  # damped, at 1090 rpm
    m = modal(rig, 1090 * RPM, n_modes=6)
    bending = [(f, d) for f, z, k, d in zip(m.frequency_hz, m.damping_ratio, m.kind,
                                            m.direction) if k == "lateral" and z < 0.3]
    (fh, dh), (fv, dv) = bending[:2]
    assert (dh, dv) == ("horizontal", "vertical")
    assert 0.9 < fh / fv < 0.97
    (vertical, *_) = bode.peak_speeds("seal")["vertical"]
    assert vertical == pytest.approx(1090, rel=0.01)
    peak_x, peak_y = bode.amplitude("seal", "x").max(), bode.amplitude("seal", "y").max()
    assert peak_y > 1.2 * peak_x
    assert 10 < peak_y < 100  # um, 0-pk


def test_static_bearing_loads(rig):
    """The 'auto' bearing loads are the rigid-pin reactions and carry the whole rotor weight."""
    loads = support_reactions(rig)
    mass = sum(d.mass for d in rig.disks) + sum(
        e.material.rho * math.pi / 4 * (e.outer_diameter**2 - e.inner_diameter**2) * e.length
        for e in rig.elements
    )
    assert loads.sum() == pytest.approx(mass * rig.gravity, rel=1e-9)
    assert loads == pytest.approx([56.55, 50.83], abs=0.05)  # a 10.95 kg rotor
    for b, w in zip(rig.bearings, loads):
        assert b.model.load == pytest.approx(w)
        assert b.model.describe()["type"] == "short_journal"
        eps = [b.model.static_eccentricity(v * RPM) for v in (700, 1090, 1500)]
        assert 0.75 < eps[2] < eps[1] < eps[0] < 0.86  # speed-dependent film


def test_contact_and_friction(rig):
    """mu = 0.3 (published); horizontal point contact on +x; the clearance lies inside the
    no-rub horizontal amplitude at the seal at 700 rpm, so that the unbalance brings the shaft
    into contact (the paper's set-up); the seal stiffness keeps the explicit scheme stable at
    the paper's dt (omega_c dt < 2)."""
    c = rig.contact
    assert c.friction == pytest.approx(0.3)
    assert c.kind == "point" and c.direction == 0.0
    assert c.rotor_radius == pytest.approx(0.021)
    from rubsim.analysis.unbalance import unbalance_response

    r = unbalance_response(rig, [700 * RPM], dofs=[rig.dofs.rotor("seal", "x")])
    amplitude = r.amplitude("seal", "x")[0] * 1e-6
    assert 0.1 * amplitude < c.clearance < 0.3 * amplitude
    from rubsim.assembly import assemble
    from rubsim.integrate.advice import time_step_advice
    from rubsim.simulation.run import contact_spec

    s = assemble(rig, 700 * RPM)
    with pytest.warns(UserWarning, match="contact mode"):  # 5.5 steps per period, stated
        advice = time_step_advice(s.M, s.K, contact_spec(rig), 1e-4)
    assert 1.0 < advice.omega_dt < 1.3  # docs/modarot.md: 1.15


def stats_of(result):
    from rubsim.study.findings import contact_stats

    return contact_stats(result, 1.5)


@pytest.fixture(scope="module")
def short_runs(rig):
    """3 s runs with rub at 700 and 1090 rpm (statistics after 1.5 s)."""
    import warnings

    from rubsim.simulation.options import RunOptions
    from rubsim.simulation.run import simulate

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return {s: simulate(rig, RunOptions(duration=3.0, speed_rpm=s, settle=1.5))
                for s in (700.0, 1090.0)}


def test_rub_intermittent_below_critical_continuous_near_it(short_runs):
    """The calibration targets for the contact (seed paper): 2-4 contacts per rubbing arc once
    per revolution with a nearly constant peak force and a peak force of 0.03-0.08 of the
    static bearing load at 700 rpm; one continuous contact per revolution at 1090 rpm."""
    from rubsim.calibrate.response import contacts_per_arc, peak_normal_force
    from rubsim.study.findings import CONTACTS_PER_ARC_700, contact_stats

    low, near = short_runs[700.0], short_runs[1090.0]
    lo, hi = CONTACTS_PER_ARC_700  # the study's reading of "2 to 4", +-0.5 contact
    assert lo <= contacts_per_arc(low, 1.5) <= hi  # 1.94 in 3 s, 1.99 in 10 s
    assert np.bincount(stats_of(low).events_per_arc).argmax() == 2  # most arcs: 2 contacts
    stats = contact_stats(low, 1.5)
    assert 0.9 <= stats.n_arcs / stats.n_revolutions <= 1.1  # one rubbing arc per revolution
    force, k, arc_peaks = low.after(1.5)["normal_force"].values, 0, []
    for n in stats.events_per_arc:  # largest force of each rubbing arc
        arc_peaks.append(max(force[stats.starts[i]:stats.stops[i]].max() for i in range(k, k + n)))
        k += n
    assert np.std(arc_peaks) < 0.2 * np.mean(arc_peaks)  # "almost constant" (10 % in 10 s)
    load = np.mean(support_reactions(load_rig("modarot")))
    assert 0.03 <= peak_normal_force(low, 1.5) / load <= 0.08
    assert contacts_per_arc(near, 1.5) == pytest.approx(1.0, abs=0.05)
    assert 0.9 <= contact_stats(near, 1.5).events_per_rev <= 1.1


def _refined(data: dict, factor: int) -> dict:
    """The same rig with every shaft section cut into ``factor`` times more elements."""
    out = {**data, "shaft": [dict(s) for s in data["shaft"]]}
    beams = [s for s in out["shaft"] if s.get("type", "beam") == "beam"]
    for s in beams:
        s["elements"] *= factor
    # node numbers: a coupling stays one element, each beam section grows by ``factor``
    old_first, new_first = [1], [1]
    for orig, new in zip(data["shaft"], out["shaft"]):
        old_first.append(old_first[-1] + orig.get("elements", 1))
        new_first.append(new_first[-1] + new.get("elements", 1))
    remap = dict(zip(old_first, new_first))
    assert set(remap) >= set(data["labels"].values())
    out["labels"] = {k: remap[v] for k, v in data["labels"].items()}
    return out


def test_mesh_converged():
    """Refining every section twice moves the torsional frequencies < 0.2 % and the lateral
    ones < 0.05 % (linear torsion elements converge from above, O(h^2))."""
    text = resources.files("rubsim.rigs").joinpath("modarot.toml").read_text()
    data = tomllib.loads(text)
    base = mode_frequencies(build_rig(parse_rig(data)), 1090 * RPM)
    fine = mode_frequencies(build_rig(parse_rig(_refined(data, 2))), 1090 * RPM)
    t0, t1 = base["torsional"][:3], fine["torsional"][:3]
    assert np.all(np.abs(t1 / t0 - 1) < 0.002)
    assert np.all(t1 <= t0 * (1 + 1e-9))
    assert fine["lateral"][:2] == pytest.approx(base["lateral"][:2], rel=5e-4)


def test_notes_state_provenance(rig):
    """The rig file says what is published, assumed, calibrated and not reached."""
    assert {"published", "assumed", "calibrated", "provisional"} <= set(rig.notes)
