"""The time-step warnings are computed once per rig, speed and dt, then read from the cache."""

from __future__ import annotations

import warnings

import rubsim.simulation.run as run_module
from rubsim.config.loader import load_rig
from rubsim.simulation.options import RunOptions


def test_second_run_reuses_the_warnings_without_the_modal_solve(tmp_path, monkeypatch):
    monkeypatch.setenv("RUBSIM_CACHE_DIR", str(tmp_path))
    calls = []
    real = run_module.warn_unresolved_modes

    def counted(*args, **kwargs):
        calls.append(args)
        return real(*args, **kwargs)

    monkeypatch.setattr(run_module, "warn_unresolved_modes", counted)
    rig = load_rig("two_disk")
    seen = []
    for speed in (700, 700, 800):
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            run_module.simulate(rig, RunOptions(duration=0.01, speed_rpm=speed))
        seen.append(sorted(str(w.message) for w in caught))
    assert len(calls) == 2  # 700 rpm once, 800 rpm once
    assert seen[0] == seen[1] and any("shifts" in m for m in seen[0])
    assert len(list(tmp_path.glob("advice-*.json"))) == 2
    monkeypatch.setenv("RUBSIM_CACHE_DIR", "off")
    run_module.simulate(rig, RunOptions(duration=0.01, speed_rpm=700))
    assert len(calls) == 3


def test_an_edited_module_changes_the_cache_key(tmp_path, monkeypatch):
    """Advice cached by one build of rubsim is not reused by an edited one."""
    from rubsim.simulation import advice_cache

    fake = tmp_path / "pkg"
    (fake / "sub").mkdir(parents=True)
    (fake / "__init__.py").write_text("")
    module = fake / "sub" / "advice.py"
    module.write_text("x = 1\n")
    monkeypatch.setattr(advice_cache.rubsim, "__file__", str(fake / "__init__.py"))
    advice_cache.code_fingerprint.cache_clear()
    before = advice_cache.code_fingerprint()
    module.write_text("x = 22\n")  # another size: another fingerprint whatever the clock
    advice_cache.code_fingerprint.cache_clear()
    after = advice_cache.code_fingerprint()
    advice_cache.code_fingerprint.cache_clear()
    assert before != after
