"""The seal's static placement and the two static states against closed forms.

References: beam theory for the sag of a uniform shaft under its own weight (Timoshenko &
Gere, *Mechanics of Materials*: 5 q L^4/(384 E I) + q L^2/(8 kappa G A) at mid-span); the
seed paper's eq. 25 at rest, K(Omega) x_s = W; for two bearings, the rigid-pin reactions R_j
are statically determinate, so under eq. 25 each journal sinks by exactly -K_b,j^-1 (0, R_j)
on top of the film-equilibrium sag (a rigid-body motion, in the null space of the shaft's K).
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from rubsim.analysis.static import (
    bearing_line_at,
    seal_interference,
    static_deflection,
    static_load_vector,
)
from rubsim.assembly import assemble, gravity_vector
from rubsim.elements.bearings import ConstantBearing, ShortJournalBearing
from rubsim.elements.shaft import section_properties
from rubsim.model.components import Housing, Material, ShaftElement
from rubsim.model.rig import BearingSupport, Contact, Rig
from rubsim.units import RPM

STEEL = Material("steel", E=211e9, G=81.2e9, rho=7810.0)
L, D, N_EL, G = 1.0, 0.04, 10, 9.81
SEAL = 5  # mid-span node


def _housing() -> Housing:
    mass = np.array([20.0, 20.0, 20.0, 0.3, 0.3, 0.5])
    k = mass * (2 * np.pi * np.array([60.0, 70.0, 80.0, 40.0, 45.0, 50.0])) ** 2
    return Housing(mass, 0.02 * np.sqrt(k * mass), k, np.array([0.0, 0.1, 0.01]))


def rig_with_seal(bearing=None, **contact) -> Rig:
    """A uniform shaft on two bearings at its ends, a seal at mid-span on a sprung housing."""
    bearing = bearing or ConstantBearing(1e12, 0, 0, 1e12)
    elements = tuple(ShaftElement(i, L / N_EL, D, 0.0, STEEL) for i in range(N_EL))
    base = dict(node=SEAL, kind="point", clearance=5e-6, stiffness=1e7, friction=0.3,
                rotor_radius=D / 2)
    return Rig(
        name="seal-test",
        n_nodes=N_EL + 1,
        node_z=np.linspace(0, L, N_EL + 1),
        elements=elements,
        bearings=tuple(BearingSupport(n, bearing) for n in (0, N_EL)),
        housing=_housing(),
        contact=Contact(**(base | contact)),
        gravity=G,
    )


def short_journal(load: float) -> ShortJournalBearing:
    return ShortJournalBearing(diameter=0.04, length=0.02, radial_clearance=60e-6,
                               viscosity=0.02, load=load)


def closed_form_sag() -> float:
    sec = section_properties(ShaftElement(0, L, D, 0.0, STEEL))
    q = STEEL.rho * sec.area * G
    return 5 * q * L**4 / (384 * STEEL.E * sec.inertia) + q * L**2 / (
        8 * sec.kappa * STEEL.G * sec.area
    )


@pytest.mark.parametrize("direction", [0.0, np.pi / 2, -np.pi / 2, 2.0])
@pytest.mark.parametrize("state", ["film_equilibrium", "linearised"])
def test_static_reference_offset_moves_the_interference_by_the_offset(direction, state):
    """Seal centred on the rotor's static position plus an offset o: the interference is
    -o . n - clearance exactly, whatever the sag, the state and the speed."""
    o = np.array([3e-6, -7e-6])
    rig = rig_with_seal(direction=direction, offset=tuple(o))
    n = np.array([np.cos(direction), np.sin(direction)])
    for speed in (50.0, 150.0):
        s = seal_interference(rig, speed, state)
        assert s.interference == pytest.approx(-o @ n - 5e-6, abs=1e-18)
        np.testing.assert_allclose(s.seal_centre - s.rotor, o, atol=1e-18)
    centred = seal_interference(replace(rig, contact=replace(rig.contact, offset=(0.0, 0.0))),
                                50.0, state)
    assert centred.interference == pytest.approx(-5e-6, abs=1e-18)
    assert not centred.in_contact and centred.normal_force == 0.0


def test_annular_seal_offset_and_preload():
    """Annular seal: the gap is clearance - |o| along the offset; a clearance of -2 µm
    centred on the rotor interferes by 2 µm with force k_c 2 µm."""
    rig = rig_with_seal(kind="annular", offset=(3e-6, 4e-6))
    s = seal_interference(rig, 100.0)
    assert s.interference == pytest.approx(5e-6 - 5e-6, abs=1e-18)
    assert s.direction == pytest.approx(np.arctan2(-4.0, -3.0))
    pre = seal_interference(rig_with_seal(kind="annular", clearance=-2e-6), 100.0)
    assert pre.interference == pytest.approx(2e-6, abs=1e-18)
    assert pre.in_contact and pre.normal_force == pytest.approx(1e7 * 2e-6, rel=1e-12)


def test_arc_seal_facing_away_cannot_touch():
    """An arc seal on the +x side with the rotor displaced to -x: interference > 0 by
    geometry, but no contact at rest (the arc does not face it)."""
    rig = rig_with_seal(kind="arc", arc=(-0.5, 0.5), clearance=1e-6, offset=(5e-6, 0.0))
    s = seal_interference(rig, 100.0)
    assert s.interference == pytest.approx(4e-6, abs=1e-18)
    assert not s.facing and not s.in_contact and s.normal_force == 0.0


def test_bearing_line_reference_sees_the_sag_in_closed_form():
    """A seal centred on the bearing line under a point contact facing down: the rotor's
    mid-span sag w (beam theory) enters the interference, w + o_y - clearance, and a
    preload adds to it exactly."""
    sag = closed_form_sag()
    down = -np.pi / 2
    for clearance, oy in ((5e-6, 0.0), (5e-6, -20e-6), (-3e-6, 10e-6)):
        rig = rig_with_seal(direction=down, reference="bearing_line", clearance=clearance,
                            offset=(1e-6, oy))
        s = seal_interference(rig, 100.0)
        assert -s.rotor[1] == pytest.approx(sag, rel=1e-6)
        np.testing.assert_allclose(s.bearing_line, 0.0, atol=1e-18)
        assert s.interference == pytest.approx(sag + oy - clearance, rel=1e-6)


def test_contact_origin_compensates_the_housing_sag():
    """The seal centre is placed at static equilibrium: the housing sags g / w_y^2 under
    its weight, so the origin of the contact law sits that much above the seal centre."""
    rig = rig_with_seal(reference="bearing_line")
    s = seal_interference(rig, 100.0)
    sag_h = G / (2 * np.pi * 70.0) ** 2
    np.testing.assert_allclose(s.contact_origin - s.seal_centre, [0.0, sag_h], rtol=1e-9,
                               atol=1e-18)


def _two_short_journals() -> Rig:
    rig = rig_with_seal()
    load = G * STEEL.rho * np.pi * D**2 / 4 * L / 2  # symmetric: half the weight each
    b = short_journal(load)
    return replace(rig, bearings=tuple(BearingSupport(n, b) for n in (0, N_EL)))


def test_eq25_static_state_is_K_inverse_W():
    """'linearised' solves K(Omega) x_s = W (paper eq. 25), checked on the assembled K with
    a dense solve; 'film_equilibrium' adds the static reactions."""
    rig = _two_short_journals()
    speed = 1000 * RPM
    K = assemble(rig, speed).K.toarray()
    W = gravity_vector(rig)
    free = np.setdiff1d(np.arange(rig.dofs.size), rig.dofs.rotor_dofs("rz"))
    expected = np.zeros(rig.dofs.size)
    expected[free] = np.linalg.solve(K[np.ix_(free, free)], W[free])
    got = static_deflection(rig, speed, "linearised").displacement
    np.testing.assert_allclose(got, expected, rtol=1e-9, atol=1e-15)
    np.testing.assert_array_equal(static_load_vector(rig, "linearised")[0], W)
    assert not np.allclose(static_deflection(rig, speed, "film_equilibrium").displacement,
                           expected)


def test_eq25_differs_from_film_equilibrium_by_the_journal_sinks_and_moves_with_speed():
    """With two bearings, eq. 25 = film equilibrium + the rigid-body motion of the journals
    sinking by -K_b(Omega)^-1 (0, R): horizontally R k_xy / det K_b (the cross-coupled
    term), which changes with speed; the seal's interference from the bearing line follows."""
    rig = replace(_two_short_journals(), contact=replace(_two_short_journals().contact,
                                                         reference="bearing_line"))
    dofs = rig.dofs
    seen = []
    for rpm in (700.0, 1090.0, 1500.0):
        speed = rpm * RPM
        fe = static_deflection(rig, speed, "film_equilibrium")
        lin = static_deflection(rig, speed, "linearised").displacement
        sinks = []
        for b, R in zip(rig.bearings, fe.bearing_loads):
            Kb = b.model.coefficients(speed)[0]
            sinks.append(-np.linalg.solve(Kb, [0.0, R]))
            kxx, kxy, kyx, kyy = Kb.ravel()
            assert sinks[-1][0] == pytest.approx(R * kxy / (kxx * kyy - kxy * kyx), rel=1e-12)
        w = rig.node_z[SEAL] / L
        expected = (1 - w) * sinks[0] + w * sinks[1]
        diff = [lin[dofs.rotor(SEAL, a)] - fe.displacement[dofs.rotor(SEAL, a)] for a in "xy"]
        np.testing.assert_allclose(diff, expected, rtol=1e-7, atol=1e-13)
        s = seal_interference(rig, speed, "linearised")
        np.testing.assert_allclose(s.bearing_line, 0.0, atol=1e-18)
        assert s.interference == pytest.approx(lin[dofs.rotor(SEAL, "x")] - 5e-6, abs=1e-15)
        seen.append(s.interference)
    assert np.ptp(seen) > 1e-6  # µm-scale change of the static interference with speed


def test_film_equilibrium_bearing_line_is_the_bearing_centres():
    """Under film equilibrium the journals sit at their short-bearing equilibrium e_0 from
    the bearing centres, which the coordinates leave out: the bearing line at mid-span of a
    symmetric rig is -e_0."""
    rig = _two_short_journals()
    speed = 1000 * RPM
    e0 = rig.bearings[0].model.static_position(speed)
    np.testing.assert_allclose(bearing_line_at(rig, SEAL, speed, "film_equilibrium"), -e0,
                               rtol=1e-12)
    np.testing.assert_allclose(bearing_line_at(rig, SEAL, speed, "linearised"), 0.0, atol=0)
    assert e0[0] > 0 and e0[1] < 0  # below the centre, shifted in the spin direction


def test_bad_static_state_named():
    with pytest.raises(ValueError, match="static_state 'sagging'"):
        static_deflection(rig_with_seal(), 10.0, "sagging")


def test_reference_bearing_load_is_the_more_loaded_pin_reaction():
    """Force ratios (study and calibration) divide by the larger of the rigid-pin reactions."""
    from rubsim.analysis.static import reference_bearing_load, support_reactions
    from rubsim.config.loader import load_rig

    rig = load_rig("modarot")
    loads = np.abs(support_reactions(rig))
    assert reference_bearing_load(rig) == max(loads)
    assert reference_bearing_load(rig) > loads.sum() / 2  # modarot is not symmetric
