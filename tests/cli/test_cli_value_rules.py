"""One rule each for option values: the speeds of the linear analyses and the settle time.

Reference: issue 9, item 10 (bode accepted 0 rpm on oil-film bearings while modal and
campbell refused it; ``report --settle -1`` was accepted while ``simulate`` refused it) and
item 3 (non-finite and absurd option values), through the shared limits.
"""

from __future__ import annotations

import pytest
from synthetic import make_result
from typer.testing import CliRunner

from rubsim.cli import app

runner = CliRunner()


def _one_error_line(res, *needles: str) -> None:
    assert res.exit_code == 2, res.output
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: "), res.stderr
    for needle in needles:
        assert needle in lines[0]


@pytest.mark.parametrize(
    ("args", "needles"),
    [
        (["modal", "modarot", "--modes", "2", "--speed", "0"], ("--speed", "oil-film")),
        (["campbell", "two_disk", "--speeds", "0:1000:3", "--modes", "2"], ("--speeds", "0 rpm")),
        (["bode", "two_disk", "--node", "disk2", "--speeds", "0:1000:3"], ("--speeds", "0 rpm")),
        (["modal", "friswell_5_9_1", "--speed", "nan"], ("--speed", "nan")),
        (["modal", "friswell_5_9_1", "--speed", "1e300"], ("--speed", "1e+300")),
        (["modal", "two_disk", "--speed", "1e-300"], ("--speed", "1e-300")),
        (["simulate", "two_disk", "--speed", "1e-300", "--duration", "0.1"],
         ("--speed", "0.01")),
        (["bode", "friswell_5_9_1", "--node", "disk2", "--speeds", "nan:1000:3"],
         ("--speeds",)),
        (["simulate", "two_disk", "--speed", "700", "--duration", "0.1", "--friction", "11"],
         ("friction", "allowed 0 .. 2")),
        (["simulate", "two_disk", "--speed", "700", "--duration", "inf"],
         ("--duration", "finite")),
        (["simulate", "two_disk", "--speed", "700", "--duration", "0.1", "--clearance", "50000"],
         ("clearance", "larger than the rotor radius at the contact (25 mm)")),
        (["paper", "--rig", "two_disk", "--duration", "nan"], ("--duration", "finite")),
        (["paper", "--rig", "two_disk", "--duration", "2", "--settle", "-1"], ("settle: -1 s",)),
    ],
)
def test_speed_and_value_rules_are_the_same_everywhere(args, needles):
    """0 rpm on oil-film bearings, NaN, 1e300 and μ = 11: one error line, exit 2."""
    _one_error_line(runner.invoke(app, args), *needles)


def test_modal_without_speed_on_constant_bearings_is_at_rest():
    """With speed-independent bearings the default is 0 rpm (oil-film rigs: 1000 rpm,
    tests/cli/test_cli_boundary.py)."""
    res = runner.invoke(app, ["modal", "friswell_5_9_1", "--modes", "2", "--json"])
    assert res.exit_code == 0, res.output
    assert '"speed_rpm": 0.0' in res.stdout


@pytest.mark.parametrize(("settle", "needle"), [("-1", "settle: -1 s"), ("nan", "--settle 'nan'"),
                                                ("5", "shorter than the run")])
def test_report_settle_follows_the_simulate_rule(tmp_path, settle, needle):
    """report --settle -1 / nan / longer than the run: refused before any figure is drawn."""
    run = make_result(rub=True).save(tmp_path / "run.nc")
    out = tmp_path / "rep"
    res = runner.invoke(app, ["report", str(run), "--out", str(out), "--settle", settle])
    _one_error_line(res, needle)
    assert not out.exists() or not any(out.iterdir())


@pytest.mark.parametrize(
    ("extra", "starts"),
    [
        (["--friction", "11"], "error: --friction: 11 is not a plausible friction coefficient"),
        (["--clearance", "1e6"], "error: --clearance 1e+06 µm: 1 m is not a plausible clearance"),
        (["--clearance", "30000"], "error: --clearance 30000 µm: 0.03 m is larger than the rotor"),
        (["--contact-stiffness", "1e9"], "error: --contact-stiffness 1e+09 MN/m: 1e15 N/m"),
        (["--contact", "foo"], "error: --contact: must be 'implicit' or 'explicit'"),
        (["--static-state", "x"], "error: --static-state: must be"),
        (["--record-every", "0"], "error: --record-every: must be >= 1"),
        (["--record", "foo"], "error: --record: unknown probe group 'foo'"),
        (["--settle", "5"], "error: --settle: 5 s: must be >= 0 s and shorter than the run"),
        (["--dt", "1"], "error: --dt: 1 s is not a plausible time step"),
    ],
)
def test_simulate_errors_name_the_option_not_the_runoptions_field(extra, starts):
    """Issue 9: lines said ``friction:`` / ``duration:`` (RunOptions fields); the user gave
    ``--friction``. Values given in µm or MN/m are shown as given beside the SI reason."""
    res = runner.invoke(app, ["simulate", "two_disk", "--speed", "700", "--duration", "0.5",
                              *extra])
    _one_error_line(res)
    assert res.stderr.startswith(starts), res.stderr


@pytest.mark.parametrize(
    ("extra", "needle"),
    [
        (["--record-rate", "5000", "--record-every", "2"],
         "give --record-every N or --record-rate HZ, not both"),
        (["--record-rate", "3000"], "give 3333.33 (N = 3) or 2500 (N = 4)"),
        (["--record-rate", "20000"], "at most 10000 Hz"),
        (["--record-rate", "0"], "give a rate > 0 Hz"),
        (["--record-rate", "-5"], "give a rate > 0 Hz"),
        (["--record-rate", "1"], "--record-rate 1: 10000 is more than the run's 5000 steps"),
        (["--record-rate", "nan"], "--record-rate 'nan': expected a plain finite number"),
        (["--record-rate", "100", "--dt", "0"], "--dt: a time step must be greater than 0"),
    ],
)
def test_record_rate_is_refused_in_one_line(extra, needle):
    res = runner.invoke(app, ["simulate", "two_disk", "--speed", "700", "--duration", "0.5",
                              *extra])
    _one_error_line(res, needle)


def test_record_rate_keeps_the_same_records_as_record_every(tmp_path):
    """--record-rate 2500 at dt = 1e-4 s is --record-every 4: the same file records."""
    import numpy as np
    import xarray as xr

    files = {}
    for name, extra in (("rate", ["--record-rate", "2500"]), ("every", ["--record-every", "4"])):
        files[name] = tmp_path / f"{name}.nc"
        res = runner.invoke(app, ["simulate", "two_disk", "--speed", "700", "--duration", "0.1",
                                  "--out", str(files[name]), *extra])
        assert res.exit_code == 0, res.output
    with xr.open_dataset(files["rate"]) as a, xr.open_dataset(files["every"]) as b:
        assert a.sizes["time"] == 251 and a.attrs["record_every"] == 4
        np.testing.assert_allclose(np.diff(a["time"].values), 4e-4, rtol=1e-9)
        np.testing.assert_array_equal(a["rotor_displacement"].values,
                                      b["rotor_displacement"].values)
