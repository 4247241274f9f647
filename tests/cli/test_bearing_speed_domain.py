"""Where a bearing model is defined is the model's own answer (``speed_problem``,
``default_modal_rpm``): the command line asks every bearing, so a new type with a limited
speed range is checked without editing ``cli_common``."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from rubsim.cli_common import UsageError, check_bearing_speeds, default_modal_speed
from rubsim.config.loader import load_rig
from rubsim.elements.bearing_models import ConstantBearing


class SlowOnlyBearing(ConstantBearing):
    """A spring-damper defined only up to 2000 rpm (a new type with a speed range)."""

    def speed_problem(self, speeds, where):
        if np.max(speeds) > 2000 * 2 * math.pi / 60:
            return f"{where} holds only up to 2000 rpm"
        return None

    def default_modal_rpm(self):
        return 300.0


def _with_slow_bearing():
    rig = load_rig("friswell_5_9_1")
    bearings = list(rig.bearings)
    bearings[1] = dataclasses.replace(bearings[1], model=SlowOnlyBearing(1e6, 0.0, 0.0, 1e6))
    return rig.replace(bearings=tuple(bearings))


def test_a_new_bearing_type_says_where_it_is_defined():
    rig = _with_slow_bearing()
    check_bearing_speeds(rig, [100.0, 2000.0], "--speeds")  # within: accepted
    with pytest.raises(UsageError, match="--speeds: bearing 2 \\(node .*\\) holds only up to"):
        check_bearing_speeds(rig, [100.0, 2500.0], "--speeds")
    assert default_modal_speed(rig) == 300.0
    assert default_modal_speed(load_rig("friswell_5_9_1")) == 0.0


def test_oil_film_and_table_bearings_keep_their_rules():
    modarot = load_rig("modarot")  # short-journal oil films
    with pytest.raises(UsageError, match="--speed: 0 rpm: the oil-film bearing 1 .* needs the "
                                         "journal to turn; give speeds > 0 rpm"):
        check_bearing_speeds(modarot, [0.0], "--speed")
    check_bearing_speeds(modarot, [1.0], "--speed")
    assert default_modal_speed(modarot) == 1000.0
