"""Strings from a results file go into report.md as text, never as Markdown or HTML (item 9)."""

from __future__ import annotations

import re

import pytest
from synthetic import make_result

from rubsim.report.markdown import md_text
from rubsim.report.writer import write_report

HOSTILE = "<img src=x onerror=alert(1)> [click](http://evil) **bold** | col\n# heading $x$"


def test_md_text_neutralises_markup():
    out = md_text(HOSTILE)
    assert "<img" not in out and "&lt;img" in out
    assert "\n" not in out
    assert "\\[click\\](http://evil)" in out
    assert "\\*\\*bold\\*\\*" in out and "\\|" in out and "\\#" in out and "\\$x\\$" in out
    assert md_text("two_disk") == "two\\_disk"


@pytest.fixture(scope="module")
def hostile_report(tmp_path_factory):
    run = make_result(rub=True, stations=("seal",))
    run.dataset.attrs["rig"] = HOSTILE
    out = tmp_path_factory.mktemp("hostile") / "rep"
    return write_report(run, out_dir=out).read_text()


def test_rig_name_from_the_file_is_escaped(hostile_report):
    assert "<img" not in hostile_report
    assert "[click](http://evil)" not in hostile_report
    assert "&lt;img src=x onerror=alert(1)&gt;" in hostile_report
    # the table keeps its columns: the hostile "|" is escaped
    row = next(line for line in hostile_report.splitlines() if line.startswith("| rig |"))
    assert len(re.findall(r"(?<!\\)\|", row)) == 3  # two cells: | rig | value |


def test_title_stays_one_line(hostile_report):
    first, second = hostile_report.splitlines()[:2]
    assert first.startswith("# Rub symptoms: ") and "\\# heading" in first
    assert second == ""
