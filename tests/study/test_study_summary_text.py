"""The study report's plain-words summary names what is not reproduced, and the rig's own
record of its known limits (``[notes] provisional``) when it has one."""

from __future__ import annotations

from types import SimpleNamespace

from rubsim.study.paper_report import _summary_section


def _study():
    ratio = {"ratio": 2.5, "within_2x": False}
    fine = {"ratio": 1.1, "within_2x": True}
    lead = {
        "findings": [
            {"held": True, "claim": "orbits shrink", "speed_rpm": 700.0, "why_not": ""},
            {"held": False, "claim": "settles after 3 s", "speed_rpm": 1090.0,
             "why_not": "steady from 0.2 s"},
        ],
        "comparison": [{"speed_rpm": 1090.0, "housing_rms_um": fine,
                        "torsional_rms_urad": ratio, "force_ratio": 0.154},
                       {"speed_rpm": 700.0, "housing_rms_um": fine,
                        "torsional_rms_urad": fine, "force_ratio": 0.0388}],
    }
    return SimpleNamespace(schemes={"implicit": lead})


def test_summary_lists_misses_misfits_and_the_rigs_known_limits():
    rig = SimpleNamespace(notes={"provisional": "torsion at 1090 rpm 2.2x *the paper*"})
    text = "\n".join(_summary_section(_study(), ["implicit"], rig))
    assert "**Reproduced** (1 of 2 findings" in text
    assert "settles after 3 s at 1090 rpm (steady from 0.2 s)" in text
    assert "torsional RMS at 1090 rpm (2.5× the paper)" in text
    assert "housing RMS at 1090" not in text  # within x2: not a misfit
    assert "Known limits of this rig" in text
    assert r"2.2x \*the paper\*" in text  # rig-file text is escaped


def test_summary_without_notes_has_no_known_limits_line():
    text = "\n".join(_summary_section(_study(), ["implicit"], SimpleNamespace(notes={})))
    assert "Known limits" not in text


def test_force_ratio_outside_2x_is_a_misfit_like_the_rms():
    # before: 0.154 was printed as "3.1× the paper" but neither flagged nor in the summary
    from rubsim.study.paper_report import ratio_force

    text = "\n".join(_summary_section(_study(), ["implicit"], SimpleNamespace(notes={})))
    assert "force ratio at 1090 rpm (3.08× the paper's 0.05)" in text
    assert "force ratio at 700" not in text  # 0.78×: within ×2
    assert ratio_force({"force_ratio": 0.154}).endswith("✘**")
    assert "✘" not in ratio_force({"force_ratio": 0.0388})
