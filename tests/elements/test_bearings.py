"""Tests of rubsim.elements.bearings.

The short-bearing checks compare the closed forms against (a) Friswell et al., *Dynamics of
Rotating Machines* (2010), Example 5.5.1, and (b) an independent numerical integration, in
rubsim axes, of the short-bearing (Ocvirk 1952) solution of the Reynolds equation, whose
finite differences give the linearised K and C.
"""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from rubsim.elements.bearings import (
    BearingModel,
    BearingTableRangeWarning,
    ConstantBearing,
    ShortBearingValidityWarning,
    ShortJournalBearing,
    TabulatedBearing,
    short_bearing_dimensionless_coefficients,
    short_bearing_eccentricity,
)
from rubsim.units import RPM

# Friswell et al. (2010), Example 5.5.1.
EX = {"diameter": 0.1, "length": 0.03, "radial_clearance": 1e-4, "viscosity": 0.1, "load": 525.0}
EX_SPEED = 1500 * RPM
EX_EPS = 0.2663
EX_K = np.array([[12.81, 16.39], [-25.06, 8.815]]) * 1e6  # N/m
EX_C = np.array([[232.9, -81.92], [-81.92, 294.9]]) * 1e3  # N s/m

_THETA_NODES, _THETA_WEIGHTS = np.polynomial.legendre.leggauss(400)
_Z_NODES, _Z_WEIGHTS = np.polynomial.legendre.leggauss(2)  # exact for the parabola in z


def film_force(b: ShortJournalBearing, omega: float, q, qdot=(0.0, 0.0)) -> np.ndarray:
    """Oil-film force on the journal by numerical integration of the short-bearing pressure.

    Reference: Ocvirk (1952); Friswell et al. (2010) §5.5. Written directly in rubsim axes,
    independently of the library's closed forms. A bearing point at angle ``theta`` (from +x
    towards +y) sees the film ``h = c - x cos(theta) - y sin(theta)``; the journal surface
    moves at ``Omega R`` in +theta. Dropping the circumferential pressure flow, the Reynolds
    equation ``d/dz(h^3 dp/dz) = 6 eta (Omega dh/dtheta + 2 dh/dt)`` with ``p(+-L/2) = 0``
    gives ``p = 3 eta (Omega dh/dtheta + 2 dh/dt) (z^2 - L^2/4) / h^3``. Guembel's condition
    keeps ``p > 0`` only, which happens where ``g = Omega dh/dtheta + 2 dh/dt < 0``;
    ``g = A sin(theta) - B cos(theta)`` is negative on exactly one half-turn, which is
    integrated with Gauss-Legendre (and z with 2-point Gauss, exact). The force on the
    journal is ``-integral p (cos theta, sin theta) R dtheta dz``.
    """
    c, eta, R, L = b.radial_clearance, b.viscosity, b.diameter / 2, b.length
    x, y = q
    xd, yd = qdot
    A = omega * x - 2.0 * yd
    B = omega * y + 2.0 * xd
    theta0 = math.atan2(B, A)  # g = sqrt(A^2 + B^2) sin(theta - theta0)
    lo, hi = theta0 + math.pi, theta0 + 2.0 * math.pi
    th = 0.5 * (lo + hi) + 0.5 * (hi - lo) * _THETA_NODES
    wth = 0.5 * (hi - lo) * _THETA_WEIGHTS
    z = 0.5 * L * _Z_NODES
    wz = 0.5 * L * _Z_WEIGHTS
    h = c - x * np.cos(th) - y * np.sin(th)
    dh_dtheta = x * np.sin(th) - y * np.cos(th)
    dh_dt = -xd * np.cos(th) - yd * np.sin(th)
    p = (
        3.0
        * eta
        * (omega * dh_dtheta + 2.0 * dh_dt)[:, None]
        / h[:, None] ** 3
        * (z[None, :] ** 2 - L**2 / 4.0)
    )
    p = np.maximum(p, 0.0)  # no-op on the positive half-turn, kept as the stated condition
    pz = p @ wz  # integral over z
    return -R * np.array([np.sum(wth * pz * np.cos(th)), np.sum(wth * pz * np.sin(th))])


def fd_coefficients(b: ShortJournalBearing, omega: float) -> tuple[np.ndarray, np.ndarray]:
    """K and C by central differences of :func:`film_force` about the static position."""
    q0 = b.static_position(omega)
    dq = 1e-5 * b.radial_clearance
    dv = dq * omega
    K = np.empty((2, 2))
    C = np.empty((2, 2))
    for j in range(2):
        e = np.zeros(2)
        e[j] = 1.0
        K[:, j] = -(film_force(b, omega, q0 + dq * e) - film_force(b, omega, q0 - dq * e)) / (
            2 * dq
        )
        C[:, j] = -(film_force(b, omega, q0, dv * e) - film_force(b, omega, q0, -dv * e)) / (
            2 * dv
        )
    return K, C


def rel_err(a: np.ndarray, ref: np.ndarray) -> float:
    """Largest entry error relative to the Frobenius norm of the reference matrix."""
    return float(np.max(np.abs(a - ref)) / np.linalg.norm(ref))


@pytest.fixture
def example() -> ShortJournalBearing:
    return ShortJournalBearing(**EX)


# -- Friswell Example 5.5.1 ------------------------------------------------------------------


def test_friswell_example_551_eccentricity(example):
    """Friswell et al. (2010) Example 5.5.1: eps = 0.2663."""
    eps = example.static_eccentricity(EX_SPEED)
    assert abs(eps - EX_EPS) / EX_EPS < 0.005
    assert example.minimum_film_thickness(EX_SPEED) == pytest.approx(1e-4 * (1 - eps))


def test_friswell_example_551_book_frame(example):
    """Friswell et al. (2010) Example 5.5.1: K and C in the book's load-aligned frame."""
    K, C = example.book_frame_coefficients(EX_SPEED)
    np.testing.assert_allclose(K, EX_K, rtol=0.005)
    np.testing.assert_allclose(C, EX_C, rtol=0.005)


def test_example_rubsim_frame_is_transformed_book_frame(example):
    """Load along -y: rubsim K, C = R K_book R^T with R = R(alpha + pi/2) = I (module doc).

    Invariants of the rotation (trace, determinant, skew part kxy - kyx) are those of the
    book matrices of Friswell et al. (2010) Example 5.5.1; the damping stays symmetric.
    """
    K, C = example.coefficients(EX_SPEED)
    np.testing.assert_allclose(K, EX_K, rtol=0.005)
    np.testing.assert_allclose(C, EX_C, rtol=0.005)
    assert np.trace(K) == pytest.approx(np.trace(EX_K), rel=0.005)
    assert np.linalg.det(K) == pytest.approx(np.linalg.det(EX_K), rel=0.01)
    assert K[0, 1] - K[1, 0] == pytest.approx(EX_K[0, 1] - EX_K[1, 0], rel=0.005)
    assert np.trace(C) == pytest.approx(np.trace(EX_C), rel=0.005)
    assert np.linalg.det(C) == pytest.approx(np.linalg.det(EX_C), rel=0.01)
    np.testing.assert_allclose(C, C.T, rtol=1e-12)


@pytest.mark.parametrize("load_angle_deg", [0.0, 30.0, 200.0])
def test_general_load_angle_is_a_rotation(load_angle_deg):
    """For a load at alpha, K = R K_book R^T and C = R C_book R^T with R = R(alpha + pi/2)
    (module doc); trace, determinant and skew part kxy - kyx of Friswell et al. (2010)
    Example 5.5.1 are invariant, C stays symmetric, and the journal sits at alpha + phi."""
    alpha = math.radians(load_angle_deg)
    b = ShortJournalBearing(**EX, load_angle=alpha)
    K, C = b.coefficients(EX_SPEED)
    Kb, Cb = b.book_frame_coefficients(EX_SPEED)
    beta = alpha + math.pi / 2
    R = np.array([[math.cos(beta), -math.sin(beta)], [math.sin(beta), math.cos(beta)]])
    np.testing.assert_allclose(K, R @ Kb @ R.T, rtol=1e-12, atol=1e-9 * np.abs(Kb).max())
    np.testing.assert_allclose(C, R @ Cb @ R.T, rtol=1e-12, atol=1e-9 * np.abs(Cb).max())
    assert np.trace(K) == pytest.approx(np.trace(EX_K), rel=0.005)
    assert np.linalg.det(K) == pytest.approx(np.linalg.det(EX_K), rel=0.01)
    assert K[0, 1] - K[1, 0] == pytest.approx(EX_K[0, 1] - EX_K[1, 0], rel=0.005)
    assert np.linalg.det(C) == pytest.approx(np.linalg.det(EX_C), rel=0.01)
    np.testing.assert_allclose(C, C.T, rtol=1e-12)
    x, y = b.static_position(EX_SPEED)
    assert math.hypot(x, y) == pytest.approx(EX_EPS * EX["radial_clearance"], rel=0.005)
    assert math.remainder(
        math.atan2(y, x) - alpha - b.attitude_angle(EX_SPEED), 2 * math.pi
    ) == pytest.approx(0.0, abs=1e-12)


@pytest.mark.parametrize("load_angle_deg", [-90.0, 0.0, 30.0, 200.0])
def test_cross_coupling_drives_forward_whirl(load_angle_deg):
    """Spin +x -> +y: the film force -K q has a positive component along the forward
    tangent (-sin b, cos b) for a displacement along (cos b, sin b), at the Example 5.5.1
    operating point (Friswell et al. 2010, §5.5: cross-coupling destabilises forward whirl).
    """
    b = ShortJournalBearing(**EX, load_angle=math.radians(load_angle_deg))
    K, _ = b.coefficients(EX_SPEED)
    for beta in np.linspace(0.0, 2.0 * math.pi, 24, endpoint=False):
        q = np.array([math.cos(beta), math.sin(beta)])
        t = np.array([-math.sin(beta), math.cos(beta)])
        assert t @ (-K @ q) > 0.0
    assert K[0, 1] - K[1, 0] > 0.0


# -- independent numerical Reynolds integration ------------------------------------------------


@pytest.mark.parametrize("load_angle_deg", [-90.0, 30.0, 200.0])
@pytest.mark.parametrize("speed_rpm", [60.0, 300.0, 1500.0, 6000.0])
def test_static_equilibrium_balances_load(load_angle_deg, speed_rpm):
    """The numerically integrated short-bearing film force (Ocvirk 1952) at the computed
    static position balances the load: magnitude and direction within 0.5 %."""
    alpha = math.radians(load_angle_deg)
    b = ShortJournalBearing(**EX, load_angle=alpha)
    omega = speed_rpm * RPM
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ShortBearingValidityWarning)
        f = film_force(b, omega, b.static_position(omega))
    assert np.linalg.norm(f) == pytest.approx(EX["load"], rel=0.005)
    # film force must point against the load, i.e. along alpha + pi
    direction_error = math.remainder(math.atan2(f[1], f[0]) - (alpha + math.pi), 2 * math.pi)
    assert abs(direction_error) < 0.005


@pytest.mark.parametrize("load_angle_deg", [-90.0, 30.0, 200.0])
@pytest.mark.parametrize("speed_rpm", [60.0, 300.0, 1500.0, 6000.0])
def test_linearised_coefficients_match_finite_differences(load_angle_deg, speed_rpm):
    """Central differences of the numerically integrated film force (Ocvirk 1952) with
    respect to journal displacement and velocity, in rubsim axes, reproduce the rotated
    closed-form K and C of Friswell et al. (2010) §5.5 within 1 %."""
    b = ShortJournalBearing(**EX, load_angle=math.radians(load_angle_deg))
    omega = speed_rpm * RPM
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ShortBearingValidityWarning)
        K, C = b.coefficients(omega)
        K_fd, C_fd = fd_coefficients(b, omega)
    assert rel_err(K, K_fd) < 0.01
    assert rel_err(C, C_fd) < 0.01
    if load_angle_deg == -90.0:  # no rotation: entrywise too
        np.testing.assert_allclose(K, K_fd, rtol=0.01)
        np.testing.assert_allclose(C, C_fd, rtol=0.01)


# -- physics trends and scaling -----------------------------------------------------------------


def test_eccentricity_limits():
    """Short-bearing load equation (Friswell et al. 2010, §5.5): eps decreases with speed;
    eps ~ 1 / (pi Ss) for Ss -> inf and 1 - eps^2 ~ 2 sqrt(Ss) for Ss -> 0."""
    speeds = np.geomspace(1e-6, 1e5, 34)
    b = ShortJournalBearing(**EX)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ShortBearingValidityWarning)
        eps = np.array([b.static_eccentricity(s) for s in speeds])
    assert np.all(np.diff(eps) < 0.0)
    assert eps[0] > 0.999 and eps[-1] < 0.01
    for Ss in (1e3, 1e6):
        assert short_bearing_eccentricity(Ss) == pytest.approx(1 / (math.pi * Ss), rel=0.01)
    for Ss in (1e-6, 1e-9):
        e = short_bearing_eccentricity(Ss)
        assert (1 - e) * (1 + e) == pytest.approx(2 * math.sqrt(Ss), rel=0.01)


def test_eccentricity_root_is_the_quartic_root_to_machine_precision():
    """The eccentricity solves Friswell's quartic (in eps^2 for light loads, 1 - eps^2 for
    heavy ones) as scipy's Brent method does, from Ss = 1e-9 to 1e9, relative to eps and to
    1 - eps alike (the bracketed Newton solver replaced brentq to save the import of
    scipy.optimize)."""
    from scipy.optimize import brentq

    pi2 = math.pi**2
    for Ss in np.geomspace(1e-9, 1e9, 721):
        if Ss >= 1:
            s = brentq(lambda s, S=Ss: (1 - s) ** 4 - S**2 * s * (16 * s + pi2 * (1 - s)), 0, 1,
                       xtol=1e-300, rtol=1e-15)
            ref = math.sqrt(s)
        else:
            u = brentq(lambda u, S=Ss: u**4 - S**2 * (1 - u) * (16 * (1 - u) + pi2 * u), 0, 1,
                       xtol=1e-300, rtol=1e-15)
            ref = math.sqrt(1 - u)
        eps = short_bearing_eccentricity(Ss)
        assert eps == pytest.approx(ref, rel=2e-14)
        assert 1 - eps == pytest.approx(1 - ref, rel=2e-14, abs=1e-300)


def test_double_viscosity_half_speed_same_coefficients(example):
    """Dimensionless coefficients depend on Ss only (Friswell et al. 2010, §5.5): doubling eta
    and halving Omega keeps Ss, eps, K c / W and C c Omega / W; so K is equal, C doubles."""
    other = ShortJournalBearing(**{**EX, "viscosity": 2 * EX["viscosity"]})
    K1, C1 = example.coefficients(EX_SPEED)
    K2, C2 = other.coefficients(EX_SPEED / 2)
    assert other.static_eccentricity(EX_SPEED / 2) == pytest.approx(
        example.static_eccentricity(EX_SPEED), rel=1e-12
    )
    np.testing.assert_allclose(K2, K1, rtol=1e-10)
    np.testing.assert_allclose(C2, 2 * C1, rtol=1e-10)


@settings(max_examples=25, deadline=None)
@given(
    D=st.floats(0.02, 0.5),
    ld=st.floats(0.1, 1.0),
    c_over_r=st.floats(5e-4, 3e-3),
    eta=st.floats(0.005, 0.2),
    W=st.floats(50.0, 5e4),
    target_Ss=st.floats(0.05, 20.0),
)
def test_dimensionless_coefficients_depend_on_sommerfeld_only(D, ld, c_over_r, eta, W, target_Ss):
    """Any bearing run at the same modified Sommerfeld number has the same K c / W and
    C c Omega / W as the formulas at that eps (Friswell et al. 2010, §5.5)."""
    b = ShortJournalBearing(D, ld * D, c_over_r * D / 2, eta, W)
    omega = target_Ss * 8 * W * b.radial_clearance**2 / (D * eta * b.length**3)
    eps = short_bearing_eccentricity(target_Ss)
    a, bb = short_bearing_dimensionless_coefficients(eps)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ShortBearingValidityWarning)
        K, C = b.book_frame_coefficients(omega)
    np.testing.assert_allclose(K * b.radial_clearance / W, a, rtol=1e-9)
    np.testing.assert_allclose(C * b.radial_clearance * omega / W, bb, rtol=1e-9)


def test_coefficients_many_matches_loop(example):
    speeds = np.array([300.0, 1500.0, 4000.0]) * RPM
    K, C = example.coefficients_many(speeds)
    assert K.shape == C.shape == (3, 2, 2)
    for i, s in enumerate(speeds):
        Ki, Ci = example.coefficients(s)
        np.testing.assert_allclose(K[i], Ki)
        np.testing.assert_allclose(C[i], Ci)


# -- validity checks and warnings ---------------------------------------------------------------


@pytest.mark.parametrize("speed", [0.0, -10.0])
def test_nonpositive_speed_raises(example, speed):
    with pytest.raises(ValueError, match="speed must be > 0"):
        example.coefficients(speed)
    with pytest.raises(ValueError, match="speed must be > 0"):
        example.coefficients_many([100.0, speed])


def test_high_eccentricity_warns_once(example):
    with warnings.catch_warnings(record=True) as rec:
        warnings.simplefilter("always")
        example.coefficients(1.0)
        example.coefficients(0.5)
        example.static_eccentricity(0.2)
    assert len(rec) == 1
    assert issubclass(rec[0].category, ShortBearingValidityWarning)
    assert "eccentricity ratio" in str(rec[0].message)


def test_long_bearing_warns():
    with pytest.warns(ShortBearingValidityWarning, match="L/D"):
        ShortJournalBearing(**{**EX, "length": 0.15})


def test_invalid_geometry_raises():
    with pytest.raises(ValueError, match="load"):
        ShortJournalBearing(**{**EX, "load": 0.0})


def test_short_bearing_describe_roundtrip(example):
    d = example.describe()
    assert d["type"] == "short_journal"
    again = ShortJournalBearing(**d["parameters"])
    np.testing.assert_array_equal(
        again.coefficients(EX_SPEED)[0], example.coefficients(EX_SPEED)[0]
    )


# -- constant bearing ---------------------------------------------------------------------------


def test_constant_bearing():
    b = ConstantBearing(1e7, 2e5, -3e5, 2e7, cxx=1e3, cyy=2e3)
    assert isinstance(b, BearingModel)
    K, C = b.coefficients(123.0)
    np.testing.assert_array_equal(K, [[1e7, 2e5], [-3e5, 2e7]])
    np.testing.assert_array_equal(C, [[1e3, 0.0], [0.0, 2e3]])
    K[0, 0] = 0.0  # a returned copy must not alias the model
    assert b.coefficients(0.0)[0][0, 0] == 1e7
    Kn, Cn = b.coefficients_many([0.0, 10.0, 20.0])
    assert Kn.shape == Cn.shape == (3, 2, 2)
    np.testing.assert_array_equal(Kn[2], [[1e7, 2e5], [-3e5, 2e7]])
    again = ConstantBearing(**b.describe()["parameters"])
    np.testing.assert_array_equal(again.coefficients(0.0)[1], C)


# -- tabulated bearing --------------------------------------------------------------------------


def _table(n: int = 5) -> dict[str, np.ndarray]:
    s = np.linspace(100.0, 500.0, n)
    return {
        "speeds": s,
        "kxx": 1e7 + 1e4 * s,
        "kxy": 2e4 * s,
        "kyx": -3e4 * s,
        "kyy": 2e7 - 1e4 * s,
        "cxx": 1e4 - 5.0 * s,
        "cxy": np.zeros(n),
        "cyx": np.zeros(n),
        "cyy": 1e4 + s**2 / 100,
    }


def test_tabulated_passes_through_table_points():
    t = _table()
    b = TabulatedBearing(**t)
    K, C = b.coefficients_many(t["speeds"])
    np.testing.assert_allclose(K[:, 0, 0], t["kxx"])
    np.testing.assert_allclose(K[:, 0, 1], t["kxy"])
    np.testing.assert_allclose(K[:, 1, 0], t["kyx"])
    np.testing.assert_allclose(K[:, 1, 1], t["kyy"])
    np.testing.assert_allclose(C[:, 0, 0], t["cxx"])
    np.testing.assert_allclose(C[:, 1, 1], t["cyy"])
    K1, C1 = b.coefficients(t["speeds"][2])
    np.testing.assert_allclose(K1, K[2])
    np.testing.assert_allclose(C1, C[2])


@settings(max_examples=30, deadline=None)
@given(
    steps=st.lists(st.floats(0.1, 10.0), min_size=3, max_size=8),
    rises=st.lists(st.floats(0.0, 1e6), min_size=8, max_size=8),
)
def test_tabulated_is_monotone_between_monotone_data(steps, rises):
    """PCHIP does not overshoot monotone data (Fritsch & Carlson 1980)."""
    speeds = np.concatenate([[0.0], np.cumsum(steps)])
    kxx = np.concatenate([[1e6], 1e6 + np.cumsum(rises[: len(steps)])])  # non-decreasing
    b = TabulatedBearing(speeds, kxx, -kxx, kxx, kxx)
    fine = np.linspace(speeds[0], speeds[-1], 400)
    K, _ = b.coefficients_many(fine)
    tol = 1e-9 * kxx[-1]
    assert np.all(np.diff(K[:, 0, 0]) >= -tol)
    assert np.all(np.diff(K[:, 0, 1]) <= tol)
    assert np.all(K[:, 0, 0] >= kxx[0] - tol) and np.all(K[:, 0, 0] <= kxx[-1] + tol)


def test_tabulated_error_outside_range():
    b = TabulatedBearing(**_table())
    with pytest.raises(ValueError, match=r"speed 600\.0 rad/s .*\[100\.0, 500\.0\]"):
        b.coefficients(600.0)
    with pytest.raises(ValueError, match="outside the bearing table range"):
        b.coefficients_many([200.0, 50.0])


def test_tabulated_hold_outside_range_warns_once():
    t = _table()
    b = TabulatedBearing(**t, extrapolate="hold")
    with warnings.catch_warnings(record=True) as rec:
        warnings.simplefilter("always")
        K_hi, _ = b.coefficients(1e4)
        K_lo, C_lo = b.coefficients_many([1.0, 2.0])
        b.coefficients(700.0)
    assert len(rec) == 1
    assert issubclass(rec[0].category, BearingTableRangeWarning)
    assert "10000.0 rad/s" in str(rec[0].message)
    assert issubclass(BearingTableRangeWarning, RuntimeWarning)
    assert K_hi[0, 0] == pytest.approx(t["kxx"][-1])
    np.testing.assert_allclose(K_lo[:, 1, 1], t["kyy"][0])
    np.testing.assert_allclose(C_lo[:, 0, 0], t["cxx"][0])


@pytest.mark.parametrize("speeds", [[100.0, 300.0, 200.0], [100.0, 200.0, 200.0]])
def test_tabulated_unsorted_speeds_raise(speeds):
    k = np.ones(3)
    with pytest.raises(ValueError, match=r"strictly increasing.*speeds\[2\]"):
        TabulatedBearing(speeds, k, k, k, k)


def test_tabulated_shape_mismatch_and_describe():
    with pytest.raises(ValueError, match="kxy must have the same shape"):
        TabulatedBearing([1.0, 2.0], [1.0, 2.0], [1.0], [1.0, 2.0], [1.0, 2.0])
    b = TabulatedBearing(**_table(), extrapolate="hold")
    again = TabulatedBearing(**b.describe()["parameters"])
    np.testing.assert_array_equal(again.coefficients(250.0)[0], b.coefficients(250.0)[0])
