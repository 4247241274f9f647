"""Property: RunOptions either holds finite, in-range values or refuses with one
``field: reason`` line naming one of its fields; never another exception.

Reference: issue 9, item 3 (non-finite and absurd option values).
"""

from __future__ import annotations

import dataclasses
import math

from hypothesis import given, settings
from hypothesis import strategies as st

from rubsim.simulation.options import RunOptions

FIELDS = {f.name for f in dataclasses.fields(RunOptions)}
NUMERIC = ("duration", "speed_rpm", "dt", "motor_bandwidth_hz", "record_every", "clearance",
           "contact_stiffness", "friction", "settle")
BAD = st.sampled_from([math.nan, math.inf, -math.inf, 0, 0.0, -1.0, 1e300, 1e-300, -1e300,
                       True, "700", None, 3, 2.5, 1e-12])
GOOD = {"duration": 2.0, "speed_rpm": 700.0}


@settings(max_examples=150, deadline=None)
@given(st.dictionaries(st.sampled_from(NUMERIC), BAD, min_size=1, max_size=3))
def test_run_options_accept_plausible_values_or_name_the_field(changes):
    kwargs = {**GOOD, **changes}
    try:
        opts = RunOptions(**kwargs)
    except ValueError as err:
        msg = str(err)
        assert "\n" not in msg
        field = msg.split(":", 1)[0]
        assert field in FIELDS | {"speed", "profile"}, msg
        return
    for name in NUMERIC:
        value = getattr(opts, name)
        if value is not None:
            assert not isinstance(value, (bool, str)) and math.isfinite(value), (name, value)
            assert abs(value) < 1e200, (name, value)
    assert 0 < opts.dt < opts.duration
