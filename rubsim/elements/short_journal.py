"""Plain cylindrical oil-film journal bearing: short-bearing (Ocvirk) theory.

The static eccentricity under a constant load, the pi-film (half-Sommerfeld) force
linearised about it, and the coefficients rotated into the rubsim axes
(:class:`ShortJournalBearing`, a :class:`rubsim.elements.bearing_models.BearingModel`).

References
----------
.. [1] M. I. Friswell, J. E. T. Penny, S. D. Garvey, A. W. Lees, *Dynamics of Rotating
   Machines*, Cambridge University Press, 2010, §5.5 (short-bearing static equilibrium,
   stiffness and damping coefficients; Example 5.5.1).
.. [2] F. W. Ocvirk, "Short-bearing approximation for full journal bearings", NACA TN 2808,
   1952.
.. [3] D. Childs, *Turbomachinery Rotordynamics*, Wiley, 1993 (linearised fluid-film bearing
   coefficients).
"""

from __future__ import annotations

import math
import warnings
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from rubsim.elements.bearing_models import BearingModel, _as_speeds
from rubsim.units import RPM

__all__ = [
    "ShortBearingValidityWarning",
    "ShortJournalBearing",
    "short_bearing_dimensionless_coefficients",
    "short_bearing_eccentricity",
]

#: Eccentricity ratio above which the short-bearing linearisation is flagged as unreliable.
ECCENTRICITY_WARNING_LIMIT = 0.9
#: Length-to-diameter ratio above which short-bearing theory is flagged as questionable.
SHORT_BEARING_LD_LIMIT = 1.0


class ShortBearingValidityWarning(RuntimeWarning):
    """Short-bearing theory or its linearisation is used outside its reliable range."""


def short_bearing_eccentricity(sommerfeld: float) -> float:
    """Static eccentricity ratio of a short bearing from its modified Sommerfeld number.

    Short-bearing theory with a pi-film gives the load capacity (Friswell et al. 2010, §5.5;
    Ocvirk 1952)::

        W = (eta Omega D L^3 / (8 c^2)) * eps sqrt(16 eps^2 + pi^2 (1 - eps^2)) / (1 - eps^2)^2

    so with ``Ss = D Omega eta L^3 / (8 W c^2)`` the ratio ``eps`` is the unique root in
    (0, 1) of ``(1 - eps^2)^4 = Ss^2 eps^2 (16 eps^2 + pi^2 (1 - eps^2))``, i.e. of Friswell's
    quartic in ``eps^2``: ``eps^8 - 4 eps^6 + (6 - Ss^2 (16 - pi^2)) eps^4
    - (4 + pi^2 Ss^2) eps^2 + 1 = 0``. The left side decreases and the right side increases
    on (0, 1), so the root is unique; it is found by bracketed Newton steps, in ``eps^2`` for
    a light load (``Ss >= 1``) and in ``1 - eps^2`` for a heavy one, to keep relative accuracy
    at both ends.

    Parameters
    ----------
    sommerfeld : float
        Modified Sommerfeld number ``Ss = D Omega eta L^3 / (8 W c^2)``, dimensionless, > 0.

    Returns
    -------
    float
        Eccentricity ratio ``eps = e / c``, dimensionless, in (0, 1).
    """
    S = float(sommerfeld)
    if not (S > 0.0 and math.isfinite(S)):
        raise ValueError(f"the modified Sommerfeld number must be positive and finite, got {S}")
    pi2 = math.pi**2
    if S >= 1.0:  # s = eps^2, small: f decreases from f(0) = 1 to f(1) = -16 S^2

        def f(s: float) -> float:
            return (1.0 - s) ** 4 - S**2 * s * (16.0 * s + pi2 * (1.0 - s))

        def df(s: float) -> float:
            return -4.0 * (1.0 - s) ** 3 - S**2 * (32.0 * s + pi2 * (1.0 - 2.0 * s))

        return math.sqrt(_decreasing_root(f, df, 1.0 / (1.0 + pi2 * S**2)))

    def g(u: float) -> float:  # u = 1 - eps^2, small: g decreases from S^2 16 to -1
        return S**2 * (1.0 - u) * (16.0 * (1.0 - u) + pi2 * u) - u**4

    def dg(u: float) -> float:
        return -S**2 * (32.0 * (1.0 - u) + pi2 * (2.0 * u - 1.0)) - 4.0 * u**3

    return math.sqrt(1.0 - _decreasing_root(g, dg, min(0.5, math.sqrt(S))))


def _decreasing_root(f, df, x: float) -> float:
    """The root in (0, 1) of a decreasing ``f`` with ``f(0) > 0 > f(1)``, from ``x``.

    Newton steps kept inside the shrinking bracket (a bisection when a step would leave it),
    to machine precision relative to the root. Used instead of ``scipy.optimize.brentq``,
    whose package takes ~0.15 s to import on every run of a rig with oil films; agrees with
    it to 1e-14 (tests/elements/test_bearings.py).
    """
    lo, hi = 0.0, 1.0
    for _ in range(500):
        fx = f(x)
        if fx > 0:
            lo = x
        elif fx < 0:
            hi = x
        else:
            return x
        slope = df(x)
        new = x - fx / slope if slope < 0 else 0.5 * (lo + hi)
        if not lo < new < hi:
            new = 0.5 * (lo + hi)
        if abs(new - x) <= 1e-16 * new or hi - lo <= 1e-16 * hi:
            return new
        x = new
    return x


def short_bearing_dimensionless_coefficients(
    eccentricity: ArrayLike,
) -> tuple[np.ndarray, np.ndarray]:
    """Dimensionless short-bearing stiffness and damping in the load-aligned (book) frame.

    The closed forms of Friswell et al. (2010, §5.5), obtained by differentiating the
    pi-film short-bearing force about the static equilibrium (see also Childs 1993). With
    ``h0 = 1 / (pi^2 (1 - eps^2) + 16 eps^2)^(3/2)`` and ``s = sqrt(1 - eps^2)``::

        a_uu = 4 h0 (pi^2 (2 - eps^2) + 16 eps^2)
        a_uv = pi h0 (pi^2 (1 - eps^2)^2 - 16 eps^4) / (eps s)
        a_vu = -pi h0 (pi^2 (1 - eps^2)(1 + 2 eps^2) + 32 eps^2 (1 + eps^2)) / (eps s)
        a_vv = 4 h0 (pi^2 (1 + 2 eps^2) + 32 eps^2 (1 + eps^2) / (1 - eps^2))
        b_uu = 2 pi h0 s (pi^2 (1 + 2 eps^2) - 16 eps^2) / eps
        b_uv = b_vu = -8 h0 (pi^2 (1 + 2 eps^2) - 16 eps^2)
        b_vv = 2 pi h0 (pi^2 (1 - eps^2)^2 + 48 eps^2) / (eps s)

    and ``K_book = (W / c) a``, ``C_book = (W / (c Omega)) b``. The book frame ``(u, v)`` has
    ``v`` on the load line and the spin turning ``+u`` towards ``+v``; see
    :class:`ShortJournalBearing` for the rotation into rubsim axes.

    Parameters
    ----------
    eccentricity : array_like
        Static eccentricity ratio(s) ``eps``, dimensionless, in (0, 1).

    Returns
    -------
    a : numpy.ndarray, shape (..., 2, 2)
        Dimensionless stiffness ``[[a_uu, a_uv], [a_vu, a_vv]]``.
    b : numpy.ndarray, shape (..., 2, 2)
        Dimensionless damping ``[[b_uu, b_uv], [b_vu, b_vv]]``.
    """
    e = np.asarray(eccentricity, dtype=float)
    if np.any(~((e > 0.0) & (e < 1.0))):
        raise ValueError("eccentricity ratios must lie in the open interval (0, 1)")
    pi2 = np.pi**2
    e2 = e * e
    m = (1.0 - e) * (1.0 + e)  # 1 - eps^2, accurate near eps = 1
    s = np.sqrt(m)
    h0 = 1.0 / (pi2 * m + 16.0 * e2) ** 1.5

    a = np.empty(e.shape + (2, 2))
    a[..., 0, 0] = 4.0 * h0 * (pi2 * (2.0 - e2) + 16.0 * e2)
    a[..., 0, 1] = np.pi * h0 * (pi2 * m**2 - 16.0 * e2**2) / (e * s)
    a[..., 1, 0] = -np.pi * h0 * (pi2 * m * (1.0 + 2.0 * e2) + 32.0 * e2 * (1.0 + e2)) / (e * s)
    a[..., 1, 1] = 4.0 * h0 * (pi2 * (1.0 + 2.0 * e2) + 32.0 * e2 * (1.0 + e2) / m)

    b = np.empty(e.shape + (2, 2))
    b[..., 0, 0] = 2.0 * np.pi * h0 * s * (pi2 * (1.0 + 2.0 * e2) - 16.0 * e2) / e
    b[..., 0, 1] = -8.0 * h0 * (pi2 * (1.0 + 2.0 * e2) - 16.0 * e2)
    b[..., 1, 0] = b[..., 0, 1]
    b[..., 1, 1] = 2.0 * np.pi * h0 * (pi2 * m**2 + 48.0 * e2) / (e * s)
    return a, b


def _rotation(angle: float) -> np.ndarray:
    """2-D rotation matrix by ``angle`` (rad), counter-clockwise from +x towards +y."""
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, -s], [s, c]])


class ShortJournalBearing(BearingModel):
    """Plain cylindrical oil-film journal bearing, short-bearing (Ocvirk) theory.

    The journal carries a constant static load ``W`` and sits at the eccentricity where the
    pi-film short-bearing force balances it; the force is linearised about that point
    (Friswell et al. 2010, §5.5).

    Parameters
    ----------
    diameter : float
        Journal diameter D, m.
    length : float
        Bearing axial length L, m.
    radial_clearance : float
        Radial clearance c, m.
    viscosity : float
        Dynamic viscosity of the lubricant eta, Pa s.
    load : float
        Magnitude of the static load W on the journal, N (> 0).
    load_angle : float, optional
        Direction of the static load acting on the journal, rad, measured from +x towards +y;
        default ``-pi/2`` (gravity, along -y).

    Warns
    -----
    ShortBearingValidityWarning
        At construction if ``L / D > 1``; once per instance when a speed gives ``eps > 0.9``.

    Notes
    -----
    *Axis transformation.* The closed forms (:func:`short_bearing_dimensionless_coefficients`)
    are written in a load-aligned book frame ``(u, v)``: ``v`` on the load line, and the spin
    turning ``+u`` towards ``+v``. For a gravity load (along -y) that frame is the rubsim
    ``(x, y)`` frame itself if ``v`` points against the load, or the rubsim frame turned by
    180 deg if ``v`` points along it; both readings give the same matrices, since
    ``(-I) K (-I)^T = K``. A reflected frame (spin turning ``+v`` towards ``+u``) would flip
    the signs of the cross terms; it is excluded because the Example 5.5.1 values of
    Friswell et al. (2010) are reproduced sign for sign by an independent integration of the
    short-bearing Reynolds pressure written in rubsim axes with the load along -y
    (``tests/elements/test_bearings.py``).

    For a static load acting on the journal in the direction ``alpha`` (rad, from +x
    towards +y; gravity is ``alpha = -pi/2``), the book frame is the rubsim frame rotated by
    ``beta = alpha + pi/2`` in the spin sense::

        q_rubsim = R(beta) q_book,   R(beta) = [[cos beta, -sin beta],
                                                [sin beta,  cos beta]],
        K = R(beta) K_book R(beta)^T,   C = R(beta) C_book R(beta)^T.

    R is a proper rotation, so the spin sense (and with it the sign of the cross-coupling)
    is kept: ``kxy - kyx > 0``, the destabilising forward-whirl-driving tangential force.
    The static journal centre sits at ``e (cos(alpha + phi), sin(alpha + phi))``: the line of
    centres is the load direction turned by the attitude angle ``phi`` in the spin direction.

    *Assumptions:* isoviscous, laminar, incompressible film; rigid, aligned surfaces; the
    circumferential pressure flow is neglected (``L / D`` small); Guembel (half-Sommerfeld)
    cavitation, the negative half of the pressure set to zero.
    """

    def __init__(
        self,
        diameter: float,
        length: float,
        radial_clearance: float,
        viscosity: float,
        load: float,
        load_angle: float = -math.pi / 2,
    ) -> None:
        for name, value in (
            ("diameter", diameter),
            ("length", length),
            ("radial_clearance", radial_clearance),
            ("viscosity", viscosity),
            ("load", load),
        ):
            if not (math.isfinite(value) and value > 0.0):
                raise ValueError(f"{name} must be positive and finite, got {value!r}")
        if not math.isfinite(load_angle):
            raise ValueError(f"load_angle must be finite, got {load_angle!r}")
        if radial_clearance >= diameter / 2:
            raise ValueError("radial_clearance must be much smaller than the journal radius")
        self.diameter = float(diameter)
        self.length = float(length)
        self.radial_clearance = float(radial_clearance)
        self.viscosity = float(viscosity)
        self.load = float(load)
        self.load_angle = float(load_angle)
        self._rot = _rotation(self.load_angle + math.pi / 2)
        self._eps_warned = False
        ratio = self.length / self.diameter
        if ratio > SHORT_BEARING_LD_LIMIT:
            warnings.warn(
                f"L/D = {ratio:.3g} > {SHORT_BEARING_LD_LIMIT:g}: short-bearing theory is "
                "questionable (it neglects circumferential pressure flow)",
                ShortBearingValidityWarning,
                stacklevel=2,
            )

    def support_stiffness(self) -> tuple[float, float]:
        """A loaded oil film is stiff in both directions at any speed."""
        return math.inf, math.inf

    # -- static equilibrium ---------------------------------------------------------------

    def _check_speeds(self, speeds: ArrayLike) -> np.ndarray:
        arr = _as_speeds(speeds)
        if np.any(arr <= 0.0):
            bad = float(arr[np.flatnonzero(arr <= 0.0)[0]])
            raise ValueError(
                f"speed must be > 0 rad/s for an oil-film bearing (the film needs the journal "
                f"to rotate), got {bad!r}"
            )
        return arr

    def modified_sommerfeld(self, speed: float) -> float:
        """Modified Sommerfeld number ``Ss = D Omega eta L^3 / (8 W c^2)``.

        Parameters
        ----------
        speed : float
            Spin speed Omega, rad/s (> 0).

        Returns
        -------
        float
            Ss, dimensionless (Friswell et al. 2010, §5.5).
        """
        omega = float(self._check_speeds(speed)[0])
        return (
            self.diameter
            * omega
            * self.viscosity
            * self.length**3
            / (8.0 * self.load * self.radial_clearance**2)
        )

    def _eccentricities(self, speeds: np.ndarray) -> np.ndarray:
        eps = np.array([short_bearing_eccentricity(self.modified_sommerfeld(s)) for s in speeds])
        if not self._eps_warned and np.any(eps > ECCENTRICITY_WARNING_LIMIT):
            self._eps_warned = True
            i = int(np.flatnonzero(eps > ECCENTRICITY_WARNING_LIMIT)[0])
            warnings.warn(
                f"eccentricity ratio {eps[i]:.4f} > {ECCENTRICITY_WARNING_LIMIT} at "
                f"{speeds[i]:.6g} rad/s: short-bearing theory and its linearisation are "
                "unreliable (warned once per bearing)",
                ShortBearingValidityWarning,
                stacklevel=4,
            )
        return eps

    def static_eccentricity(self, speed: float) -> float:
        """Static eccentricity ratio ``eps = e / c`` under the static load.

        Parameters
        ----------
        speed : float
            Spin speed Omega, rad/s (> 0).

        Returns
        -------
        float
            eps, dimensionless, in (0, 1).
        """
        return float(self._eccentricities(self._check_speeds(speed))[0])

    def attitude_angle(self, speed: float) -> float:
        """Attitude angle ``phi``, ``tan phi = pi sqrt(1 - eps^2) / (4 eps)``.

        The angle between the load direction and the line of centres (bearing centre to
        journal centre), measured from the load direction in the spin direction.

        Parameters
        ----------
        speed : float
            Spin speed Omega, rad/s (> 0).

        Returns
        -------
        float
            phi, rad, in (0, pi/2).
        """
        eps = self.static_eccentricity(speed)
        return math.atan2(math.pi * math.sqrt((1.0 - eps) * (1.0 + eps)), 4.0 * eps)

    def static_position(self, speed: float) -> np.ndarray:
        """Static journal-centre position relative to the bearing centre, rubsim axes.

        Parameters
        ----------
        speed : float
            Spin speed Omega, rad/s (> 0).

        Returns
        -------
        numpy.ndarray, shape (2,)
            ``(x, y) = e (cos(alpha + phi), sin(alpha + phi))``, m.
        """
        e = self.static_eccentricity(speed) * self.radial_clearance
        angle = self.load_angle + self.attitude_angle(speed)
        return e * np.array([math.cos(angle), math.sin(angle)])

    def minimum_film_thickness(self, speed: float) -> float:
        """Minimum oil-film thickness ``h_min = c (1 - eps)``.

        Parameters
        ----------
        speed : float
            Spin speed Omega, rad/s (> 0).

        Returns
        -------
        float
            h_min, m.
        """
        return self.radial_clearance * (1.0 - self.static_eccentricity(speed))

    # -- coefficients ---------------------------------------------------------------------

    def _book_many(self, speeds: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        a, b = short_bearing_dimensionless_coefficients(self._eccentricities(speeds))
        scale = self.load / self.radial_clearance
        return scale * a, (scale / speeds)[:, None, None] * b

    def book_frame_coefficients(self, speed: float) -> tuple[np.ndarray, np.ndarray]:
        """Stiffness and damping in the load-aligned frame of Friswell et al. (2010, §5.5).

        Parameters
        ----------
        speed : float
            Spin speed Omega, rad/s (> 0).

        Returns
        -------
        K_book : numpy.ndarray, shape (2, 2)
            ``(W / c) a``, N/m.
        C_book : numpy.ndarray, shape (2, 2)
            ``(W / (c Omega)) b``, N s/m.
        """
        K, C = self._book_many(self._check_speeds(speed))
        return K[0], C[0]

    def coefficients(self, speed: float) -> tuple[np.ndarray, np.ndarray]:
        """See :meth:`BearingModel.coefficients`; ``speed`` must be > 0 rad/s."""
        K, C = self.coefficients_many(speed)
        return K[0], C[0]

    def coefficients_many(self, speeds: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
        """See :meth:`BearingModel.coefficients_many`; all speeds must be > 0 rad/s."""
        Kb, Cb = self._book_many(self._check_speeds(speeds))
        R = self._rot
        return R @ Kb @ R.T, R @ Cb @ R.T

    #: ``modal`` without a given speed on a rig with oil-film bearings, rpm.
    DEFAULT_MODAL_RPM = 1000.0

    def speed_problem(self, speeds: np.ndarray, where: str) -> str | None:
        """An oil film needs the journal to turn: speeds <= 0 are refused.

        Parameters
        ----------
        speeds : numpy.ndarray
            Spin speeds, rad/s.
        where : str
            The bearing, for the message.

        Returns
        -------
        str or None
            Why a speed <= 0 is refused, else None.
        """
        low = float(np.min(speeds)) / RPM
        if low <= 0.0:
            return (f"{low:g} rpm: the oil-film {where} needs the journal to turn; give "
                    "speeds > 0 rpm")
        return None

    def default_modal_rpm(self) -> float:
        """:attr:`DEFAULT_MODAL_RPM` (the film is not defined at rest)."""
        return self.DEFAULT_MODAL_RPM

    def describe(self) -> dict[str, Any]:
        """See :meth:`BearingModel.describe`."""
        return {
            "type": "short_journal",
            "parameters": {
                "diameter": self.diameter,
                "length": self.length,
                "radial_clearance": self.radial_clearance,
                "viscosity": self.viscosity,
                "load": self.load,
                "load_angle": self.load_angle,
            },
            "units": {
                "diameter": "m",
                "length": "m",
                "radial_clearance": "m",
                "viscosity": "Pa s",
                "load": "N",
                "load_angle": "rad",
            },
            "theory": "short bearing (Ocvirk), half-Sommerfeld film, Friswell et al. 2010 §5.5",
        }
