"""The paper study end to end on short runs of the small example rig (machinery, not physics).

Reference: the study contract of issues 4 and 8 (report with the paper / rubsim / ratio
tables for both contact schemes, findings marked held / not held with the figures they are
read on, the statistics window stated, study.json per speed); the physics of each piece is
tested elsewhere.
"""

from __future__ import annotations

import json

from rubsim.study.paper import StudyOptions, run_paper_study


def test_short_study_writes_report_tables_and_figures(tmp_path):
    """Eight short runs in two workers (below and near the critical, both contact schemes):
    report.md with both tables, all figures, study.json."""
    opts = StudyOptions(rig="two_disk", speeds_rpm=(700.0, 1090.0), duration=0.6, settle=0.3,
                        workers=2)
    study = run_paper_study(tmp_path, opts)
    report = (tmp_path / "report.md").read_text()
    assert "Paper / rubsim / ratio, implicit contact" in report
    assert "Paper / rubsim / ratio, explicit contact" in report
    assert "Statistics window: t = 0.3 s to 0.6 s" in report
    assert "What is reproduced and what is not" in report
    assert "The paper's findings, checked" in report
    for speed in ("700", "1090"):
        assert f"## {speed} rpm, implicit contact" in report
        assert (tmp_path / f"orbit_bearing2_{speed}rpm.png").stat().st_size > 1000
        assert (tmp_path / f"contact_spectrum_{speed}rpm.png").is_file()
        for tail in ("", "_explicit"):
            assert (tmp_path / f"peak_force_{speed}rpm{tail}.png").is_file()
            assert (tmp_path / "runs" / f"rub_{speed}rpm{tail}.nc").is_file()
    # one no-rub baseline per speed, shared by the schemes
    assert sorted(p.name for p in (tmp_path / "runs").glob("norub_*.nc")) == [
        "norub_1090rpm.nc", "norub_700rpm.nc"]
    assert "one no-rub baseline per speed for both schemes" in report
    # the explicit contact draws exactly the figures its findings are read on
    named = {n for f in study.schemes["explicit"]["findings"] for n in f["figures"]}
    assert {p.name for p in tmp_path.glob("*_explicit.png")} == named
    data = json.loads((tmp_path / "study.json").read_text())
    assert [row["speed_rpm"] for row in data["comparison"]] == [700.0, 1090.0]
    assert set(data["schemes"]) == {"implicit", "explicit"}
    for row in data["comparison"]:
        assert set(row["housing_rms_um"]) >= {"paper", "rubsim", "ratio"}
        assert set(row["torsional_rms_urad"]) >= {"paper", "rubsim", "ratio"}
        assert {"force_ratio", "contacts_per_arc", "settling_time_s", "orbit_ratio"} <= set(row)
        assert set(row["orbit_ratio"]) == {"bearing1", "bearing2"}
        for f in row["findings"]:
            assert isinstance(f["held"], bool)
            assert all((tmp_path / name).is_file() for name in f["figures"]), f
    assert data["comparison"][0]["housing_rms_um"]["paper"] == 0.1415
    assert data["options"]["settle"] == 0.3
    assert "explicit_stability" in data["linear"]
    seal = data["linear"]["seal_static"]  # the seal's static interference at every speed
    assert [round(r["speed_rpm"]) for r in seal] == [700, 1090]
    assert "| speed, rpm | interference, µm | static force, N |" in report
    assert study.wall_s > 0
