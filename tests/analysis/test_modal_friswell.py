"""Modal analysis against Friswell et al. (2010), Example 5.9.1, through the built-in rig."""

from __future__ import annotations

import numpy as np
import pytest

from rubsim.analysis.modal import modal
from rubsim.config.loader import load_rig
from rubsim.elements.disk import disk_inertia_from_geometry
from rubsim.units import RPM

# Friswell, Penny, Garvey & Lees, "Dynamics of Rotating Machines" (CUP 2010), Example 5.9.1,
# six Timoshenko elements, natural frequencies in rad/s (reproduced by ROSS's example notebook).
LATERAL_0 = [86.66, 86.66, 274.31, 274.31, 716.78, 716.78]
LATERAL_4000 = [85.39, 87.80, 251.78, 294.71, 600.18, 827.08]
WHIRL_4000 = ["backward", "forward"] * 3
TORSION = 650.41  # the first elastic torsional mode of the 5-DOF-per-node model


def book_rig():
    """The built-in rig ``friswell_5_9_1`` (the book's disks are annuli bored to 50 mm)."""
    return load_rig("friswell_5_9_1")


@pytest.fixture(scope="module")
def rig():
    return book_rig()


@pytest.mark.parametrize(
    "rpm, expected", [(0.0, LATERAL_0), (4000.0, LATERAL_4000)], ids=["0rpm", "4000rpm"]
)
def test_lateral_frequencies_match_friswell_5_9_1(rig, rpm, expected):
    """Friswell et al. (2010) Example 5.9.1: the six lowest lateral natural frequencies at
    0 and 4000 rev/min within 0.5 %; torsional and rigid modes are not mixed in."""
    res = modal(rig, rpm * RPM, n_modes=12)
    lateral = res.select("lateral")
    omega = res.eigenvalues[lateral].imag[:6]
    np.testing.assert_allclose(omega, expected, rtol=5e-3)
    # undamped system: zero damping, real (planar or circular) modes
    np.testing.assert_allclose(res.damping_ratio[lateral], 0.0, atol=1e-8)


def test_torsional_and_rigid_modes_are_classified(rig):
    """The 5-DOF-per-node model adds free-free torsion: one rigid-body mode at 0 Hz and the
    first elastic torsional mode at 650.41 rad/s (speed independent), not labelled lateral."""
    for rpm in (0.0, 4000.0):
        res = modal(rig, rpm * RPM, n_modes=12)
        assert res.kind.count("rigid") == 1
        assert res.frequency_hz[res.kind.index("rigid")] == 0.0
        tors = res.select("torsional")
        assert tors.size == 1
        assert res.eigenvalues[tors[0]].imag == pytest.approx(TORSION, rel=5e-3)
        assert res.whirl[tors[0]] is None
        rigid_shape = res.mode_shapes[res.kind.index("rigid")]
        rz = rigid_shape[res.dofs.rotor_dofs("rz")]
        np.testing.assert_allclose(np.abs(rz), 1.0, atol=1e-6)  # uniform rigid twist


def test_whirl_labels_at_4000_rpm(rig):
    """Friswell et al. (2010) Fig. 5.26 / Table 5.6: at 4000 rev/min each pair splits into a
    lower backward (85.39 rad/s) and a higher forward (87.80 rad/s) mode; the orbits of an
    isotropic rotor are circular, so no horizontal/vertical direction."""
    res = modal(rig, 4000 * RPM, n_modes=12)
    lateral = res.select("lateral")[:6]
    assert [res.whirl[j] for j in lateral] == WHIRL_4000
    np.testing.assert_allclose(np.abs(res.whirl_ratio[lateral]), 1.0, atol=1e-6)
    assert all(res.direction[j] is None for j in lateral)


def test_rig_has_the_books_disks(rig):
    """Friswell Example 5.9.1 (as reproduced by ROSS): the disks, keyed on the shaft, are
    annuli of 50 mm bore, so the shaft inside their hubs is counted once. Full disks would
    lower the first frequency by 1 %."""
    for d, do in zip(rig.disks, (0.28, 0.35)):
        mass, i_d, i_p = disk_inertia_from_geometry(do, 0.05, 0.07, 7810.0)
        assert (d.mass, d.Id, d.Ip) == pytest.approx((mass, i_d, i_p), rel=1e-12)


def test_results_export(rig):
    """to_dict is JSON-ready (Hz, rpm) and to_dataset labels modes and DOF."""
    import json

    res = modal(rig, 4000 * RPM, n_modes=8)
    d = json.loads(json.dumps(res.to_dict(shapes=True)))
    assert d["speed_rpm"] == pytest.approx(4000.0)
    assert d["modes"][1]["frequency_hz"] == pytest.approx(85.39 / (2 * np.pi), rel=5e-3)
    ds = res.to_dataset()
    assert ds.sizes == {"mode": 8, "dof": rig.dofs.size, "group": 4}
    assert ds["kind"].values[0] == "rigid"
