"""Property: a mutated rig file either loads and analyses to finite numbers, or stops with
the one-line rig-file error; never another exception, never a hang.

Reference: issue 9 ("exit 2 with exactly one error: line, or a successful run").
"""

from __future__ import annotations

import copy
import math
import os
import re
import subprocess
import sys
import tomllib
from importlib import resources
from pathlib import Path

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from rubsim.analysis.static import static_deflection
from rubsim.config.loader import RigFileError, rig_from_data
from rubsim.units import RPM

BUILTIN = ("friswell_5_9_1", "two_disk", "modarot")
TEXT = {name: resources.files("rubsim.rigs").joinpath(f"{name}.toml").read_text()
        for name in BUILTIN}
DATA = {name: tomllib.loads(text) for name, text in TEXT.items()}


def _deep(depth: int = 5000) -> list:
    x: list = []
    for _ in range(depth):
        x = [x]
    return x


BAD_VALUES = [math.nan, math.inf, -math.inf, 0, 0.0, -1.0, 1e300, 1e-300, -1e300, "abc",
              "1 furlong", "nan mm", "", True, False, [1.0, 2.0], [], {"a": 1}, 3, 1.5]


def _paths(data, path=()):
    """Every (container path, key) of the parsed rig, tables and leaves alike."""
    out = []
    items = data.items() if isinstance(data, dict) else enumerate(data)
    for k, v in items:
        out.append((*path, k))
        if isinstance(v, (dict, list)):
            out += _paths(v, (*path, k))
    return out


PATHS = {name: _paths(d) for name, d in DATA.items()}


def _at(data, path):
    for key in path:
        data = data[key]
    return data


@st.composite
def mutated_rigs(draw):
    name = draw(st.sampled_from(BUILTIN))
    data = copy.deepcopy(DATA[name])
    for _ in range(draw(st.integers(1, 2))):
        path = draw(st.sampled_from(PATHS[name]))
        try:
            parent = _at(data, path[:-1])
            parent[path[-1]]
        except (KeyError, IndexError, TypeError):
            continue  # an earlier mutation removed it
        kind = draw(st.sampled_from(["value", "value", "value", "delete", "extra", "deep"]))
        if kind == "value":
            parent[path[-1]] = draw(st.sampled_from(BAD_VALUES))
        elif kind == "delete":
            del parent[path[-1]]
        elif kind == "extra" and isinstance(parent, dict):
            parent["colour"] = "red"
        elif kind == "deep":
            parent[path[-1]] = _deep(draw(st.sampled_from([50, 5000])))
    return name, data


@settings(max_examples=100, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(mutated_rigs())
def test_mutated_rig_loads_and_analyses_or_gives_one_line_error(case):
    """load_rig + a static deflection at 500 rpm: a finite answer or one RigFileError line."""
    _, data = case
    try:
        rig = rig_from_data(data)
    except RigFileError as err:
        msg = str(err)
        assert msg and "\n" not in msg
        return
    result = static_deflection(rig, 500 * RPM)
    assert np.isfinite(result.displacement).all()
    assert np.isfinite(result.bearing_loads).all()


# --- the command line: a handful of text-level mutations of the TOML ---------------------------

_VALUE_LINE = re.compile(r"^(\w+) = (.+)$", re.MULTILINE)


@st.composite
def mutated_texts(draw):
    name = draw(st.sampled_from(BUILTIN))
    text = TEXT[name]
    lines = list(_VALUE_LINE.finditer(text))
    m = draw(st.sampled_from(lines))
    kind = draw(st.sampled_from(["nan", "inf", "1e300", "-1e300", "true", '"2"', "[[[[1]]]]",
                                 "delete", "extra", "deep"]))
    if kind == "delete":
        new = ""
    elif kind == "extra":
        new = m.group(0) + "\nbogus_key = 1"
    elif kind == "deep":
        new = f"{m.group(1)} = " + "[" * 5000 + "]" * 5000
    else:
        new = f"{m.group(1)} = {kind}"
    return text[: m.start()] + new + text[m.end():]


def _assert_exit_0_or_one_error_line(code: int, stderr: str) -> None:
    if code == 0:
        return
    assert code == 2, stderr
    lines = stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: "), stderr


@settings(max_examples=8, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(mutated_texts())
def test_cli_modal_on_a_mutated_rig_file_exits_0_or_one_error_line(tmp_path_factory, text):
    """``rubsim modal RIG --speed 500 --modes 2`` (in process): exit 0, or exit 2 + one line."""
    from typer.testing import CliRunner

    from rubsim.cli import app

    path = Path(tmp_path_factory.mktemp("fuzz")) / "rig.toml"
    path.write_text(text)
    res = CliRunner().invoke(app, ["modal", str(path), "--speed", "500", "--modes", "2"])
    assert res.exception is None or isinstance(res.exception, SystemExit), repr(res.exception)
    _assert_exit_0_or_one_error_line(res.exit_code, res.stderr)


def test_cli_process_on_a_deeply_nested_rig_file(tmp_path):
    """The real process (default recursion limit) on a 5000-deep array: one error line."""
    path = tmp_path / "rig.toml"
    path.write_text(TEXT["two_disk"].replace('clearance = "4 um"',
                                             "clearance = " + "[" * 5000 + "]" * 5000))
    proc = subprocess.run(
        [sys.executable, "-m", "rubsim", "modal", str(path), "--speed", "500", "--modes", "2"],
        capture_output=True, text=True, timeout=120, check=False,
        env={**os.environ, "PYTHONPATH": str(Path(__file__).parents[2])},
    )
    _assert_exit_0_or_one_error_line(proc.returncode, proc.stderr)
    assert proc.returncode == 2 and "nested too deeply" in proc.stderr
