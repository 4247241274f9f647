"""report.md, the PNG figures and symptoms.json written by rubsim.report.writer."""

from __future__ import annotations

import json
import re

import pytest
from synthetic import SETTLE, make_result

from rubsim.report.writer import report_json, write_report

NATURAL = {"housing": [25.41, 43.01, 51.41, 70.73, 74.22], "torsional": [132.48, 545.64, 1180.63]}


@pytest.fixture(scope="module")
def runs():
    """The seal station only: every kind of figure, fewer of them (fast)."""
    stations = ("seal",)
    return make_result(rub=True, stations=stations), make_result(rub=False, stations=stations)


@pytest.fixture(scope="module")
def report(runs, tmp_path_factory):
    out = tmp_path_factory.mktemp("report")
    rub, base = runs
    path = write_report(
        rub,
        base,
        out,
        settle=SETTLE,
        natural_frequencies=NATURAL,
        title="Synthetic rub at 700 rpm",
    )
    return path


def _reject_nan(token):
    raise ValueError(f"non-standard JSON constant {token}")


def test_report_files_exist(report):
    out = report.parent
    assert report.name == "report.md"
    assert (out / "symptoms.json").is_file()
    assert not list(out.glob("*.part")) and not list(out.glob(".*"))


def test_report_reads_top_to_bottom(report):
    text = report.read_text(encoding="utf-8")
    order = [
        text.index(h)
        for h in (
            "# Synthetic rub at 700 rpm",
            "## Run",
            "## Findings",
            "## Symptom table",
            "## Figures",
        )
    ]
    assert order == sorted(order)
    assert "✔" in text and "✘" in text
    assert "| 2X / 1X, x | 15" in text


def test_every_figure_in_the_report_is_a_png(report):
    text = report.read_text(encoding="utf-8")
    images = re.findall(r"!\[[^\]]*\]\(([^)]+)\)", text)
    assert "not drawn" not in text
    assert {
        "orbit_seal.png",
        "spectrum_seal_x.png",
        "contact_force.png",
        "housing_spectrum_x.png",
        "torsion_spectrum_seal.png",
        "speed.png",
        "full_spectrum_seal.png",
        "waterfall_seal_x.png",
    } <= set(images)
    for name in images:
        data = (report.parent / name).read_bytes()
        assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 5000, name


def test_symptoms_json_is_complete(report, runs):
    data = json.loads(
        (report.parent / "symptoms.json").read_text(encoding="utf-8"), parse_constant=_reject_nan
    )
    assert set(data) >= {"symptoms", "run", "baseline"}
    assert data["run"]["mean_speed_rpm"] == pytest.approx(700.0)
    symptoms = data["symptoms"]
    assert symptoms
    for key, entry in symptoms.items():
        assert {"value", "baseline", "present", "unit", "detail"} <= set(entry), key
        assert isinstance(entry["present"], bool)
    assert symptoms["ratio_2x_x_seal"]["present"] is True
    assert symptoms["contacts_per_arc_seal"]["baseline"] is None  # NaN becomes null
    assert data["n_present"] == sum(e["present"] for e in symptoms.values())


def test_report_json_without_baseline(runs):
    data = report_json(runs[0], None, SETTLE)
    assert data["baseline"] is None
    assert all(e["baseline"] is None for e in data["symptoms"].values())
    json.dumps(data, allow_nan=False)
