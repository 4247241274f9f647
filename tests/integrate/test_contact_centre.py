"""The contact law measures the rotor from the seal centre (ContactSpec.centre).

Reference: translation invariance of the contact geometry — moving the seal centre and the
rotor by the same vector leaves the forces unchanged; a rotor at distance delta + p from the
centre of an annular seal carries N = k_c p along the line of centres.
"""

from __future__ import annotations

import numpy as np
import pytest

from rubsim.integrate.contact import contact_forces
from rubsim.integrate.specs import ContactSpec


def _spec(kind: str, centre=(0.0, 0.0), clearance=1e-5) -> ContactSpec:
    return ContactSpec(kind=kind, rotor_dofs=(0, 1, 2), clearance=clearance, stiffness=1e7,
                       friction=0.2, rotor_radius=0.02, centre=centre)


@pytest.mark.parametrize("kind", ["point", "annular"])
def test_forces_are_invariant_under_moving_seal_and_rotor_together(kind):
    shift = np.array([3e-5, -7e-5])
    x = np.array([1.2e-5, 4e-6, 0.0])
    v = np.array([1e-3, -2e-3, 0.5])
    f0, i0 = contact_forces(_spec(kind), x, v, 100.0)
    x1 = x.copy()
    x1[:2] += shift
    f1, i1 = contact_forces(_spec(kind, tuple(shift)), x1, v, 100.0)
    assert i0[0, 0] > 0
    np.testing.assert_allclose(f1, f0, rtol=1e-9)
    np.testing.assert_allclose(i1, i0, rtol=1e-9)


def test_annular_seal_off_the_origin_pushes_along_the_line_of_centres():
    centre = np.array([-2e-5, 5e-5])
    n = np.array([0.6, 0.8])
    x = np.zeros(3)
    x[:2] = centre + (1e-5 + 2e-6) * n
    f, info = contact_forces(_spec("annular", tuple(centre)), x, np.zeros(3), 0.0)
    assert info[0, 0] == pytest.approx(1e7 * 2e-6, rel=1e-9)
    np.testing.assert_allclose(f[:2], -info[0, 0] * n, rtol=1e-9)  # no slip: no friction


def test_negative_clearance_is_a_preload_and_bad_centre_is_named():
    f, info = contact_forces(_spec("point", clearance=-3e-6), np.zeros(3), np.zeros(3), 0.0)
    assert info[0, 0] == pytest.approx(1e7 * 3e-6, rel=1e-12)
    with pytest.raises(ValueError, match="centre"):
        _spec("point", centre=(0.0, float("nan")))
    with pytest.raises(ValueError, match="clearance"):
        _spec("point", clearance=float("inf"))
