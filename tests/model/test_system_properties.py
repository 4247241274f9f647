"""Assembled system matrices of random valid rigs (property-based, hypothesis).

References: energy arguments. Kinetic energy is positive for any motion, so M is symmetric
positive definite; strain and spring energy are non-negative, so K is symmetric positive
semi-definite when the bearings are symmetric springs; gyroscopic forces do no work, so G is
skew-symmetric; damping dissipates, so the symmetric part of C is positive semi-definite.
"""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from rubsim.assembly import assemble, gravity_vector
from rubsim.config.loader import build_rig, parse_rig


def _inertias(draw) -> dict:
    """Id and Ip of a rigid disk: Ip <= 2 Id (the rig file refuses more)."""
    i_d = draw(st.floats(1e-4, 1.0))
    return {"Id": i_d, "Ip": draw(st.floats(5e-5, 1.0)) * 2.0 * i_d}


@st.composite
def rigs(draw):
    sections = [
        {
            "length": draw(st.floats(0.05, 0.6)),
            "outer_diameter": (od := draw(st.floats(0.02, 0.2))),
            "inner_diameter": draw(st.floats(0.0, 0.6)) * od,
            "material": "steel",
            "elements": draw(st.integers(1, 4)),
        }
        for _ in range(draw(st.integers(1, 3)))
    ]
    n_nodes = sum(s["elements"] for s in sections) + 1
    k = draw(st.floats(1e5, 1e9))
    bearings = [
        {
            "node": n,
            "type": "constant",
            "kxx": k,
            "kyy": draw(st.floats(0.2, 5.0)) * k,
            "cxx": draw(st.floats(0.0, 1e4)),
            "cyy": draw(st.floats(0.0, 1e4)),
            **(
                {
                    "pedestal": {
                        "mass": draw(st.floats(1.0, 500.0)),
                        "kx": 1e7,
                        "ky": 2e7,
                        "cx": 1e3,
                        "cy": 1e3,
                    }
                }
                if draw(st.booleans())
                else {}
            ),
        }
        for n in sorted({1, n_nodes})
    ]
    disks = [
        {
            "node": draw(st.integers(1, n_nodes)),
            "mass": draw(st.floats(0.1, 100.0)),
            **_inertias(draw),
        }
        for _ in range(draw(st.integers(0, 3)))
    ]
    data = {
        "rig": {"name": "random"},
        "materials": [{"name": "steel", "E": 2.1e11, "G": 8.1e10, "rho": 7850.0}],
        "shaft": sections,
        "disks": disks,
        "bearings": bearings,
        "housing": {
            "mass": 10.0,
            "inertia": [0.1, 0.1, 0.2],
            "damped_frequencies_hz": [20, 30, 40, 50, 60, 70],
            "damping_ratio": 0.05,
        },
        "damping": {
            "rayleigh_stiffness": draw(st.floats(0.0, 1e-4)),
            "internal": draw(st.floats(0.0, 1e-4)),
        },
    }
    return build_rig(parse_rig(data)), draw(st.floats(0.0, 2000.0))


@settings(max_examples=30, deadline=None)
@given(rigs())
def test_energy_properties_of_assembled_matrices(case):
    """M SPD, K symmetric PSD (symmetric bearings; the circulatory internal-damping term is
    its only skew part), G skew, C's symmetric part PSD, weight = -g x total mass in y
    (the kinetic energy of a rigid vertical translation is half the total mass)."""
    rig, speed = case
    s = assemble(rig, speed)
    M, K, C, G = (a.toarray() for a in (s.M, s.K, s.C, s.G))
    scale = np.abs(K).max()
    np.testing.assert_allclose(M, M.T, atol=1e-12 * np.abs(M).max())
    assert np.linalg.eigvalsh(M).min() > 0
    np.testing.assert_allclose(G, -G.T, atol=1e-12 * max(np.abs(G).max(), 1.0))
    K_sym = 0.5 * (K + K.T)
    assert np.linalg.eigvalsh(K_sym).min() > -1e-9 * scale
    circulatory = speed * rig.damping.internal
    if circulatory == 0.0:
        np.testing.assert_allclose(K, K.T, atol=1e-10 * scale)
    C_sym = 0.5 * (C + C.T)
    assert np.linalg.eigvalsh(C_sym).min() > -1e-9 * max(np.abs(C).max(), 1.0)
    dofs = rig.dofs
    ys = dofs.rotor_dofs("y") + [dofs.pedestal(p, "y") for p in range(dofs.n_pedestals)]
    ys.append(dofs.housing("y"))
    e_y = np.zeros(dofs.size)
    e_y[ys] = 1.0  # a rigid vertical translation of everything
    total_mass = e_y @ M @ e_y
    weight = gravity_vector(rig)
    assert np.isclose(weight[ys].sum(), -rig.gravity * total_mass, rtol=1e-12)
