"""Property test over command-line option values (issue 9): every command line ends in exit 2
with exactly one ``error:`` line on stderr, or in success — never a traceback, a boxed panel,
an internal error or a hang.

Values mix garbage text, non-finite and out-of-range numbers with plausible ones. Physical
plausibility of finite values (e.g. a friction coefficient of 10^6) is checked by the option
and rig validation; the simulation values here stay where the run is short (<= 0.03 s), so
that a valid draw is a quick successful run.
"""

from __future__ import annotations

import signal

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from typer.testing import CliRunner

from rubsim.cli import app

runner = CliRunner()
#: A command line that has not finished after this long counts as a hang, s.
HANG_S = 60

GARBAGE = st.sampled_from(
    ["abc", "", " ", "700 rpm", "10um", "1,5", "0x10", "nan", "NaN", "inf", "-inf", "1e400",
     "1e-400", "--", "-", "1e", "+", "½", "١٢", "None", "true", "'3'", "3 4", "\x00"]
) | st.text(max_size=6)
NUMBERS = st.floats(allow_nan=True, allow_infinity=True) | st.integers(-10**9, 10**12)


def _text(value) -> str:
    return value if isinstance(value, str) else repr(value) if isinstance(value, float) else str(value)


def _value(plausible):
    """A command-line value: garbage, any number, or (two times in three) a plausible one."""
    bad = st.one_of(GARBAGE, NUMBERS)
    return st.integers(0, 2).flatmap(lambda k: plausible if k else bad).map(_text)


def _speeds():
    part = _value(st.floats(0, 3000))
    count = st.integers(0, 2).flatmap(
        lambda k: st.integers(-3, 12) if k else st.one_of(st.integers(10**4 + 1, 10**12), GARBAGE)
    ).map(_text)
    structured = st.tuples(part, part, count).map(":".join)
    other = st.one_of(GARBAGE, st.lists(part, max_size=4).map(":".join))
    return st.integers(0, 2).flatmap(lambda k: structured if k else other)


def _check(args: list[str]) -> None:
    def hang(signum, frame):
        raise TimeoutError(f"no answer after {HANG_S} s: {args}")

    old = signal.signal(signal.SIGALRM, hang)
    signal.alarm(HANG_S)
    try:
        res = runner.invoke(app, args)
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, old)
    assert res.exception is None or isinstance(res.exception, SystemExit), (args, res.exception)
    if res.exit_code == 0:
        return
    lines = res.stderr.splitlines()
    assert res.exit_code == 2, (args, res.exit_code, res.stderr)
    assert len(lines) == 1 and lines[0].startswith("error: "), (args, res.stderr)
    assert "internal error" not in lines[0] and "Traceback" not in res.output, args


FUZZ = settings(max_examples=40, deadline=None, derandomize=True,
                suppress_health_check=[HealthCheck.too_slow])


@FUZZ
@given(
    command=st.sampled_from(["modal", "campbell", "bode"]),
    speed=_value(st.floats(0, 5000)),
    modes=_value(st.integers(1, 40)),
    speeds=_speeds(),
    node=st.one_of(st.sampled_from(["disk1", "disk2", "1", "7", "0", "8", "-1"]), GARBAGE),
)
def test_linear_commands_never_crash(command, speed, modes, speeds, node):
    rig = ["friswell_5_9_1"]
    args = {
        "modal": ["modal", *rig, "--speed", speed, "--modes", modes, "--json"],
        "campbell": ["campbell", *rig, "--speeds", speeds, "--modes", modes, "--json"],
        "bode": ["bode", *rig, "--node", node, "--speeds", speeds, "--json"],
    }[command]
    _check(args)


@settings(max_examples=12, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.too_slow])
@given(
    speed=_value(st.floats(300, 2000)),
    duration=_value(st.floats(0.005, 0.03)),
    dt=_value(st.floats(5e-5, 2e-4)),
    settle=st.one_of(st.none(), _value(st.floats(0, 0.004))),
    clearance=st.one_of(st.none(), _value(st.floats(1, 200))),
    friction=st.one_of(st.none(), _value(st.floats(0, 1))),
    runup=st.one_of(st.none(), st.tuples(_value(st.floats(300, 2000)),
                                         _value(st.floats(300, 2000))).map(":".join)),
    record_rate=st.one_of(st.none(), _value(st.floats(100, 20000))),
)
def test_simulate_never_crashes(speed, duration, dt, settle, clearance, friction, runup,
                                record_rate):
    args = ["simulate", "two_disk", "--duration", duration, "--dt", dt]
    args += ["--runup", runup] if runup is not None else ["--speed", speed]
    for name, value in (("--settle", settle), ("--clearance", clearance),
                        ("--friction", friction), ("--record-rate", record_rate)):
        if value is not None:
            args += [name, value]
    _check(args)
