"""Contact force laws: one generic Jacobian test every registered law passes, and the Hertz law
against closed-form results.

References: the static indentation of a power-law contact under a load F is
``delta = (F / k)^(1/n)``; an undamped frictionless impact of a mass ``m`` at speed ``V`` on a
Hertz contact ``F = k delta^(3/2)`` conserves energy (rebound at ``V``), reaches
``delta* = (5 m V^2 / (4 k))^(2/5)`` and lasts ``t* = 2.9432 delta* / V`` (Johnson, *Contact
Mechanics*, 1985, sec. 11.4, eqs. 11.23-11.24; the factor is
``2 int_0^1 (1 - x^(5/2))^(-1/2) dx``, checked here by quadrature).
"""

import numpy as np
import pytest
import scipy.sparse as sp
from scipy.integrate import quad

from rubsim.integrate import LAWS, ContactSpec, NewmarkIntegrator
from rubsim.integrate._contact_kernel import contact_eval
from rubsim.integrate.bundles import N_CONTACT_OUT
from rubsim.integrate.contact import contact_maps, contact_parameters
from rubsim.integrate.specs import CONTACT_KIND_CODES

# a rotor node (x, y, rz) against a 6-DOF housing
ROTOR = (0, 1, 2)
HOUSING = (3, 4, 5, 6, 7, 8)


def _law_contact(law: str, kind: str, **kw) -> ContactSpec:
    """A contact with the law's example parameters (``ContactLaw.example``)."""
    example = dict(LAWS[law].example) if law in LAWS else {}
    stiffness, damping = example.pop("stiffness", 3e7), example.pop("damping", 0.0)
    kw.setdefault("law_parameters", example)
    return ContactSpec(
        kind,
        ROTOR,
        clearance=2e-5,
        stiffness=stiffness,
        damping=damping,
        friction=0.3,
        rotor_radius=0.02,
        housing_dofs=HOUSING,
        arc=(-1.0, 2.0),
        offset=(0.01, 0.03, 0.05),
        regularisation_velocity=0.05,
        law=law,
        **kw,
    )


@pytest.mark.parametrize("name", sorted(LAWS))
@pytest.mark.parametrize("pd", [-0.02, 0.0, 0.03])
def test_law_derivatives_match_finite_differences(name, pd):
    """dN/dp and dN/dp' of the law's own function (the generic check of a law)."""
    law = LAWS[name]
    row = law.row(law.example)
    p = law.probe_penetration

    def n_of(pp, pdd):
        return law.function(pp, pdd, row)[0]

    nn, dn_dp, dn_dpd = law.function(p, pd, row)
    assert np.isfinite(nn) and nn == pytest.approx(n_of(p, pd))
    hp, hv = 1e-6 * p, 1e-6
    fd_p = (n_of(p + hp, pd) - n_of(p - hp, pd)) / (2 * hp)
    fd_v = (n_of(p, pd + hv) - n_of(p, pd - hv)) / (2 * hv)
    assert dn_dp == pytest.approx(fd_p, rel=1e-7)
    assert dn_dpd == pytest.approx(fd_v, rel=1e-7, abs=1e-9 * abs(dn_dp) * p)
    assert n_of(p, 0.0) > 0 and dn_dp > 0  # pushes, and harder the deeper


@pytest.mark.nojit
@pytest.mark.parametrize("name", sorted(LAWS))
@pytest.mark.parametrize("kind", ["point", "annular", "arc"])
def test_contact_jacobian_with_every_law(name, kind):
    """dg/du and dg/dv of the whole contact (geometry, law, friction, housing, torsion) with
    each registered law, against central differences."""
    con = _law_contact(name, kind)
    m = len(con.dofs)
    local = {d: i for i, d in enumerate(con.dofs)}
    amap, bmap, gmap = contact_maps(con, local, m)
    par = contact_parameters(con)
    rng = np.random.default_rng(7)
    u = 1e-6 * rng.normal(size=m)
    u[0], u[1] = 3.1e-5, 1.4e-5  # in contact whatever the kind
    v = 1e-3 * rng.normal(size=m)
    v[2] = -40.0  # slide speed near zero: the friction regularisation is active

    def g_of(uu, vv):
        g, ju, jv = np.zeros(m), np.zeros((m, m)), np.zeros((m, m))
        hit = contact_eval(CONTACT_KIND_CODES[kind], par, amap, bmap, gmap, uu, vv, 1.0, g,
                           ju, jv, np.zeros(N_CONTACT_OUT), np.zeros((4, 5)))
        assert hit
        return g, ju, jv

    _g, ju, jv = g_of(u, v)
    hu, hv = 1e-11, 1e-7
    eye = np.eye(m)
    fd_u = np.column_stack([(g_of(u + hu * e, v)[0] - g_of(u - hu * e, v)[0]) / (2 * hu)
                            for e in eye])
    fd_v = np.column_stack([(g_of(u, v + hv * e)[0] - g_of(u, v - hv * e)[0]) / (2 * hv)
                            for e in eye])
    np.testing.assert_allclose(ju, fd_u, rtol=1e-5, atol=1e-6 * np.abs(fd_u).max())
    # (a velocity change of 1 m/s weighs as one of 1 µm: a law without damping has a jv of
    # friction terms only, and rounding noise on the others)
    scale_v = max(np.abs(fd_v).max(), 1e-6 * np.abs(fd_u).max())
    np.testing.assert_allclose(jv, fd_v, rtol=1e-5, atol=1e-6 * scale_v)


def test_law_parameters_are_checked():
    with pytest.raises(ValueError, match="contact law must be one of"):
        _law_contact("coulomb", "point")
    with pytest.raises(ValueError, match="exponent must be in"):
        _law_contact("hertz", "point", law_parameters={"exponent": 0.5})
    with pytest.raises(ValueError, match="unknown parameter 'power'"):
        _law_contact("hertz", "point", law_parameters={"power": 1.5})
    con = _law_contact("hertz", "point", law_parameters={"exponent": 1.25})
    assert con.law_row()[2] == 1.25


def _mass_on_hertz(mass, k, c=0.0, exponent=1.5, **kw):
    """A point mass (x, y) moving along +x onto a rigid Hertz contact at x = 0."""
    M = sp.csr_array(mass * np.eye(2))
    C = sp.csr_array(c * np.eye(2))
    K = sp.csr_array((2, 2))
    con = ContactSpec("point", (0, 1, None), clearance=0.0, stiffness=k, law="hertz",
                      law_parameters={"exponent": exponent})
    return (M, C, K), con


def test_hertz_static_indentation():
    """A load F pressed through a damped mass settles at delta = (F / k)^(1/n)."""
    mass, k, force = 1.0, 2e9, 50.0
    for n in (1.5, 10 / 9):
        mats, con = _mass_on_hertz(mass, k, c=2e3, exponent=n)
        integ = NewmarkIntegrator(mats, dt=1e-5, speed=0.0, contacts=[con],
                                  f_static=np.array([force, 0.0]))
        res = integ.run(20000, integ.initial_state(), probes=[0])
        assert res.normal_force[-1, 0] == pytest.approx(force, rel=1e-9)
        assert res.probe_x[-1, 0] == pytest.approx((force / k) ** (1 / n), rel=1e-9)


@pytest.mark.nojit
def test_hertz_impact_conserves_energy_and_matches_johnson():
    """Undamped impact: rebound speed, deepest indentation and contact duration."""
    mass, k, speed = 2.0, 1e9, 0.1
    factor = 2 * quad(lambda x: (1 - x**2.5) ** -0.5, 0, 1, limit=200)[0]
    assert factor == pytest.approx(2.9432, abs=1e-4)
    mats, con = _mass_on_hertz(mass, k)
    dt = 1e-6
    integ = NewmarkIntegrator(mats, dt=dt, speed=0.0, contacts=[con])
    x0 = np.array([-5 * speed * dt, 0.0])  # a few steps before the contact
    res = integ.run(2500, integ.initial_state(x0, np.array([speed, 0.0])), probes=[0])
    delta_star = (5 * mass * speed**2 / (4 * k)) ** 0.4
    assert res.probe_x[:, 0].max() == pytest.approx(delta_star, rel=1e-5)
    duration = res.in_contact[:, 0].sum() * dt
    assert duration == pytest.approx(factor * delta_star / speed, abs=2 * dt)
    assert not res.in_contact[-1, 0]
    assert res.probe_v[-1, 0] == pytest.approx(-speed, rel=1e-5)  # elastic: rebounds at V
