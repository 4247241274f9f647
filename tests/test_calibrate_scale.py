"""The mass/stiffness scale of rubsim.calibrate keeps every natural frequency.

Reference: M q'' + C q' + K q = 0 and (f M) q'' + (f C) q' + (f K) q = 0 have the same
eigenvalues; the short bearing's eccentricity depends only on the Sommerfeld number
mu N L D (R/c)^2 / W (Friswell et al. 2010, sec. 5.5), unchanged when viscosity and load both
scale by f, and its coefficients K ~ W/c, C ~ W/(c Omega) then scale by f.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from rubsim.analysis.static import static_deflection, support_reactions
from rubsim.assembly import assemble
from rubsim.calibrate import (
    RPM,
    CalibrationError,
    mode_frequencies,
    read_rig_table,
    scale_mass_stiffness,
)
from rubsim.config.loader import build_rig, parse_rig

F = 1 / 2.8


@pytest.fixture(scope="module")
def rigs():
    data = read_rig_table("modarot")
    return build_rig(parse_rig(data)), build_rig(parse_rig(scale_mass_stiffness(data, F)))


def test_frequencies_unchanged_to_round_off(rigs):
    """Torsional, lateral (damped, with the speed-dependent films) and housing frequencies."""
    base, scaled = (mode_frequencies(r, 1090 * RPM) for r in rigs)
    for kind in ("torsional", "lateral", "housing"):
        assert scaled[kind] == pytest.approx(base[kind], rel=1e-9)


def test_masses_matrices_and_films_scale_by_the_factor(rigs):
    """Rotor M, K, G and bearing loads times f; housing untouched; eccentricity and static sag
    unchanged; film coefficients times f."""
    base, scaled = rigs
    a, b = assemble(base, 700 * RPM), assemble(scaled, 700 * RPM)
    rotor = np.arange(5 * base.n_nodes)
    for name in ("M", "K", "G", "C"):
        A, B = (getattr(s, name).toarray()[np.ix_(rotor, rotor)] for s in (a, b))
        assert np.abs(B - F * A).max() <= 1e-9 * np.abs(A).max()
    h = [base.dofs.housing(d) for d in ("x", "y", "z")]
    assert b.M.toarray()[h, h] == pytest.approx(a.M.toarray()[h, h], rel=1e-12)
    assert support_reactions(scaled) == pytest.approx(F * support_reactions(base), rel=1e-10)
    for p, q in zip(base.bearings, scaled.bearings):
        assert q.model.static_eccentricity(700 * RPM) == pytest.approx(
            p.model.static_eccentricity(700 * RPM), rel=1e-10)
        (Kp, Cp), (Kq, Cq) = p.model.coefficients(700 * RPM), q.model.coefficients(700 * RPM)
        assert Kq == pytest.approx(F * Kp, rel=1e-9) and Cq == pytest.approx(F * Cp, rel=1e-9)
    sag_a = static_deflection(base, 700 * RPM).displacement[rotor]
    sag_b = static_deflection(scaled, 700 * RPM).displacement[rotor]
    assert np.abs(sag_b - sag_a).max() <= 1e-8 * np.abs(sag_a).max()
    # contact, unbalance and housing are not part of the rotor train
    assert scaled.contact.stiffness == base.contact.stiffness
    assert scaled.unbalances[0].me == base.unbalances[0].me


def test_geometry_and_constant_bearings_and_bad_factor():
    """Dimensions stay as written; constant bearing coefficients scale; f <= 0 is refused."""
    data = read_rig_table("friswell_5_9_1")
    out = scale_mass_stiffness(data, 2.0)
    for sa, sb in zip(parse_rig(data).shaft, parse_rig(out).shaft):
        assert (sb.length, sb.outer_diameter) == (sa.length, sa.outer_diameter)
    for da, db in zip(parse_rig(data).disks, parse_rig(out).disks):
        assert (db.outer_diameter, db.thickness) == (da.outer_diameter, da.thickness)
    a, b = build_rig(parse_rig(data)), build_rig(parse_rig(out))
    assert [e.length for e in b.elements] == [e.length for e in a.elements]
    for p, q in zip(a.bearings, b.bearings):
        assert q.model.coefficients(100.0)[0] == pytest.approx(2 * p.model.coefficients(100.0)[0])
    assert math.isclose(sum(d.mass for d in b.disks), 2 * sum(d.mass for d in a.disks))
    for bad in (0.0, -1.0, float("inf")):
        with pytest.raises(CalibrationError, match="factor must be > 0"):
            scale_mass_stiffness(data, bad)
