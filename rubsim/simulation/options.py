"""The options of one time simulation, validated before anything is computed."""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from typing import Literal

from rubsim.errors import InputError

RPM = 2.0 * math.pi / 60.0

#: Statistics skip this much of the start of a run unless told otherwise, s (or a fifth of a
#: shorter run).
DEFAULT_SETTLE_S = 1.0
DEFAULT_SETTLE_FRACTION = 0.2


def default_settle(duration: float) -> float:
    """Seconds the statistics skip when not told: 1 s, or a fifth of a shorter record."""
    return min(DEFAULT_SETTLE_S, DEFAULT_SETTLE_FRACTION * duration)


def check_settle(settle: float, duration: float) -> None:
    """The one settle-time rule (``simulate`` and ``report``): 0 <= settle < duration.

    Raises
    ------
    rubsim.errors.InputError
        Naming the value and the duration.
    """
    if not (math.isfinite(settle) and 0.0 <= settle < duration):
        raise InputError(
            f"settle: {settle:g} s: must be >= 0 s and shorter than the run ({duration:g} s)"
        )


@dataclass(frozen=True)
class RunOptions:
    """What to simulate and how.

    Parameters
    ----------
    duration : float
        Simulated time, s.
    speed_rpm : float or None
        Constant spin speed, rpm (give this or ``profile``).
    profile : tuple of (times_s, speeds_rpm) or None
        Speed table, linearly interpolated: a run-up or coast-down is two rows.
    dt : float
        Time step, s (the paper: 1e-4).
    rub : bool
        False switches the contact off (the baseline run).
    contact_scheme : {"implicit", "explicit"}
        Contact force from the end-of-step state (Newton) or, as in the paper, from the state
        at the start of the step.
    motor : {"balance", "pi", "none"}
        Drive model: torque balancing friction (paper eq. 23), a PI speed controller, or no
        torque with the drive end held at the nominal speed.
    motor_bandwidth_hz : float
        Closed-loop bandwidth of the PI speed controller, Hz.
    initial : {"steady", "rest"}
        Start on the steady non-rubbing orbit plus static deflection (paper's step 1), or at
        rest in static equilibrium.
    record_every : int
        Keep every k-th step in the results.
    clearance, contact_stiffness, friction : float or None
        Per-run overrides of the rig's contact (m, N/m, -).
    settle : float or None
        Seconds skipped by the summary statistics; None: 1 s, or a fifth of a run shorter
        than 5 s.
    static_state : {"film_equilibrium", "linearised"} or None
        Override of the rig's static state (``[static] state``): the journals at their film
        equilibrium with the weight on the static reactions, or the seed paper's eq. 25
        (weight on the linearised films, ``x_s = K(Omega)^-1 W``). The run starts from it and
        places the seal in it.
    """

    duration: float
    speed_rpm: float | None = None
    profile: tuple[tuple[float, ...], tuple[float, ...]] | None = None
    dt: float = 1e-4
    rub: bool = True
    contact_scheme: Literal["implicit", "explicit"] = "implicit"
    motor: Literal["balance", "pi", "none"] = "balance"
    motor_bandwidth_hz: float = 2.0
    initial: Literal["steady", "rest"] = "steady"
    record_every: int = 1
    clearance: float | None = None
    contact_stiffness: float | None = None
    friction: float | None = None
    settle: float | None = None
    static_state: Literal["film_equilibrium", "linearised"] | None = None

    def __post_init__(self) -> None:
        checks = [
            (self.duration > 0, "duration", "must be > 0 s"),
            (self.dt > 0, "dt", "must be > 0 s"),
            (self.dt < self.duration, "dt", "must be shorter than the duration"),
            (self.record_every >= 1, "record_every", "must be >= 1"),
            (self.contact_scheme in ("implicit", "explicit"), "contact_scheme",
             "must be 'implicit' or 'explicit'"),
            (self.motor in ("balance", "pi", "none"), "motor", "must be balance, pi or none"),
            (self.initial in ("steady", "rest"), "initial", "must be 'steady' or 'rest'"),
            (self.motor_bandwidth_hz > 0, "motor_bandwidth_hz", "must be > 0 Hz"),
            ((self.speed_rpm is None) != (self.profile is None), "speed",
             "give either a constant speed or a speed profile"),
        ]
        checks.append((self.static_state in (None, "film_equilibrium", "linearised"),
                       "static_state", "must be 'film_equilibrium' or 'linearised'"))
        checks.append((self.clearance is None or math.isfinite(self.clearance), "clearance",
                       "must be a finite length (0 or negative is a preload)"))
        checks.append((self.contact_stiffness is None or self.contact_stiffness > 0,
                       "contact_stiffness", "must be > 0"))
        checks.append((self.friction is None or self.friction >= 0, "friction", "must be >= 0"))
        for ok, name, why in checks:
            if not ok:
                raise ValueError(f"{name}: {why}")
        if self.settle is not None:
            check_settle(self.settle, self.duration)
        if self.speed_rpm is not None and self.speed_rpm <= 0:
            raise ValueError("speed: must be > 0 rpm")
        if self.profile is not None:
            times, speeds = self.profile
            if len(times) != len(speeds) or len(times) < 2:
                raise ValueError("profile: needs at least two (time, rpm) rows")
            if any(b <= a for a, b in zip(times, times[1:])):
                raise ValueError("profile: times must be strictly increasing")
            if min(speeds) <= 0:
                raise ValueError("profile: speeds must be > 0 rpm")

    @property
    def settle_s(self) -> float:
        """Seconds skipped by the statistics."""
        if self.settle is not None:
            return self.settle
        return default_settle(self.duration)

    @property
    def n_steps(self) -> int:
        """Number of time steps."""
        return int(round(self.duration / self.dt))

    @property
    def start_speed(self) -> float:
        """Speed at t = 0, rad/s."""
        if self.speed_rpm is not None:
            return self.speed_rpm * RPM
        return self.profile[1][0] * RPM

    def to_dict(self) -> dict:
        """Plain data for the results file's metadata."""
        return asdict(self)
