"""Campbell diagram: mode tracking through crossings and 1X critical speeds."""

from __future__ import annotations

import numpy as np
import pytest
from test_modal_friswell import TORSION, book_rig
from test_unbalance_jeffcott import MASS, jeffcott_rig, jeffcott_stiffness

from rubsim.analysis.campbell import campbell, mac_matrix
from rubsim.units import RPM


@pytest.fixture(scope="module")
def friswell_campbell():
    return campbell(book_rig(), np.linspace(0, 4000, 21) * RPM, n_modes=10)


def test_backward_mode_tracked_through_the_torsional_mode(friswell_campbell):
    """Friswell et al. (2010) Example 5.9.1: the third backward lateral mode falls from
    716.78 rad/s (0 rpm) to 600.18 rad/s (4000 rpm) through the speed-independent torsional
    mode at 650.41 rad/s. Sorting by frequency would swap them at the crossing; MAC tracking
    keeps each mode on one continuous, correctly labelled line."""
    res = friswell_campbell
    w = res.eigenvalues.imag
    tors = [j for j in range(res.n_modes) if res.mode_kind(j) == "torsional"]
    assert len(tors) == 1
    t = tors[0]
    assert set(res.kind[:, t]) == {"torsional"}
    np.testing.assert_allclose(w[:, t], TORSION, rtol=5e-3)
    assert np.ptp(w[:, t]) < 1e-6 * TORSION  # no jump onto the lateral line
    b = int(np.argmin(np.abs(w[0] - 716.78) + 1e3 * (res.whirl[0] != "backward")))
    assert w[0, b] == pytest.approx(716.78, rel=5e-3)
    assert w[-1, b] == pytest.approx(600.18, rel=5e-3)
    assert np.all(np.diff(w[:, b]) < 0)  # smooth, monotone descent
    assert set(res.whirl[1:, b]) == {"backward"} and set(res.kind[:, b]) == {"lateral"}
    # the crossing happened: lateral above torsional at 0 rpm, below at 4000 rpm
    assert w[0, b] > w[0, t] and w[-1, b] < w[-1, t]
    assert res.mac[1:, [b, t]].min() > 0.9


def test_campbell_matches_modal_at_4000_rpm(friswell_campbell):
    """The tracked frequencies at 4000 rpm are the book's (Example 5.9.1)."""
    res = friswell_campbell
    lateral = sorted(res.eigenvalues[-1].imag[res.kind[-1] == "lateral"])[:6]
    np.testing.assert_allclose(lateral, [85.39, 87.80, 251.78, 294.71, 600.18, 827.08], rtol=5e-3)


def test_jeffcott_critical_speed_is_sqrt_k_over_m():
    """Jeffcott rotor (Friswell et al. 2010 §3.5): the undamped 1X critical speed is
    sqrt(k/m), with k the shaft mid-span stiffness in series with the bearings."""
    rig = jeffcott_rig(zeta=0.0)
    wn = np.sqrt(jeffcott_stiffness(1e9) / MASS)
    res = campbell(rig, np.linspace(0, 2 * wn, 21), n_modes=6)
    fwd = [c for c in res.critical_speeds() if c["whirl"] == "forward"]
    assert fwd[0]["rpm"] == pytest.approx(wn / RPM, rel=1e-4)
    assert fwd[0]["frequency_hz"] == pytest.approx(wn / (2 * np.pi), rel=1e-4)


def test_anisotropic_bearings_split_the_critical_speeds():
    """Seed paper Fig. 3: anisotropic supports (kx < ky) split the first critical speed into
    a horizontal one at sqrt(kx_eff/m) and a vertical one at sqrt(ky_eff/m); without
    gyroscopic coupling the orbits are straight lines (no whirl sense)."""
    kx, ky = 2e4, 2e5
    rig = jeffcott_rig(kx, ky, zeta=0.0)
    wx, wy = (np.sqrt(jeffcott_stiffness(kb) / MASS) for kb in (kx, ky))
    res = campbell(rig, np.linspace(0, 1.5 * wy, 16), n_modes=4)
    crit = res.critical_speeds()
    assert [c["direction"] for c in crit[:2]] == ["horizontal", "vertical"]
    assert crit[0]["rpm"] == pytest.approx(wx / RPM, rel=1e-4)
    assert crit[1]["rpm"] == pytest.approx(wy / RPM, rel=1e-4)
    assert crit[0]["whirl"] is None


def test_mac_matrix_separates_forward_and_backward():
    """MAC (Allemang & Brown 1982) of circular forward (phi_y = -i phi_x) and backward
    (phi_y = +i phi_x) shapes is 0; of a shape with itself (any complex scale) 1."""
    x = np.array([0.3, 1.0, 0.2])
    fwd = np.ravel(np.column_stack([x, -1j * x]))
    bwd = np.ravel(np.column_stack([x, 1j * x]))
    m = mac_matrix(np.column_stack([fwd, bwd]), np.column_stack([(2 - 1j) * fwd, bwd]))
    np.testing.assert_allclose(m, np.eye(2), atol=1e-12)


def test_campbell_exports(friswell_campbell):
    """to_dict in rpm/Hz is JSON-ready; to_dataset has (speed, mode)."""
    import json

    d = json.loads(json.dumps(friswell_campbell.to_dict()))
    assert d["speed_rpm"][-1] == pytest.approx(4000.0)
    assert friswell_campbell.to_dataset().sizes == {"speed": 21, "mode": 10}


def test_forward_and_backward_lateral_modes_cross():
    """Friswell et al. (2010) Example 5.9.1 to 30000 rpm (Fig. 5.27 extended): the third
    forward mode (716.78 rad/s at rest, stiffened by the gyroscopic moments) rises through
    the fourth backward mode (1066 rad/s at rest, softened), and the third backward mode
    falls through the second forward one. An isotropic rotor's forward and backward modes
    are uncoupled, so they cross rather than veer: each track keeps its whirl sense, stays
    monotone and changes shape smoothly (MAC > 0.99 between speeds)."""
    res = campbell(book_rig(), np.linspace(0, 30000, 31) * RPM, n_modes=10)
    w = res.eigenvalues.imag

    def track(start, whirl):
        return int(np.argmin(np.abs(w[0] - start) + 1e4 * (res.whirl[0] != whirl)))

    f3, b4 = track(716.78, "forward"), track(1066.2, "backward")
    b3, f2 = track(716.78, "backward"), track(274.31, "forward")
    for j, sense, step in ((f3, "forward", 1), (b4, "backward", -1), (b3, "backward", -1)):
        assert set(res.whirl[1:, j]) == {sense}
        assert np.all(step * np.diff(w[1:, j]) > 0)
    assert set(res.whirl[1:, f2]) == {"forward"} and np.all(np.diff(w[:, f2]) > 0)
    # the crossings happened: the order by frequency changed along the tracks
    assert w[0, f3] < w[0, b4] and w[-1, f3] > w[-1, b4]
    assert w[0, b3] > w[0, f2] and w[-1, b3] < w[-1, f2]
    assert res.mac[1:].min() > 0.99
