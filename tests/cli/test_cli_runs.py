"""simulate: run-size refusals, record options and --continue-from checks on the command line."""

from __future__ import annotations

import pytest
from typer.testing import CliRunner

from rubsim.cli import app

runner = CliRunner()


def _error_line(args: list[str]) -> str:
    res = runner.invoke(app, args)
    assert res.exit_code == 2, res.output
    errors = [line for line in res.output.splitlines() if line.startswith("error:")]
    assert len(errors) == 1 and "Traceback" not in res.output, res.output
    return errors[0]


@pytest.mark.parametrize(
    ("extra", "message"),
    [
        (["--duration", "1e6"], "1e+10 steps"),  # each value plausible, their ratio not
        (["--duration", "1e5", "--dt", "1e-6"], "1e+11 steps"),
        (["--record", "rotor,velocity"], "unknown probe group 'velocity'"),
        (["--record-every", "0"], "--record-every: must be >= 1"),
    ],
)
def test_run_size_and_record_mistakes_are_one_line(extra, message):
    line = _error_line(["simulate", "modarot", "--speed", "700", *extra])
    assert message in line


def test_record_every_shrinks_the_file_and_continue_checks_speed(tmp_path):
    full, sparse = tmp_path / "full.nc", tmp_path / "sparse.nc"
    base = ["simulate", "two_disk", "--speed", "700", "--duration", "0.3", "--settle", "0.1"]
    assert runner.invoke(app, [*base, "--out", str(full)]).exit_code == 0
    assert runner.invoke(app, [*base, "--out", str(sparse), "--record-every", "5"]).exit_code == 0
    assert sparse.stat().st_size < 0.5 * full.stat().st_size
    line = _error_line(["simulate", "two_disk", "--speed", "800", "--duration", "0.1",
                        "--continue-from", str(full)])
    assert "ends at 700 rpm" in line and "--allow-speed-change" in line
    res = runner.invoke(app, ["simulate", "two_disk", "--speed", "800", "--duration", "0.1",
                              "--continue-from", str(full), "--allow-speed-change"])
    assert res.exit_code == 0, res.output
