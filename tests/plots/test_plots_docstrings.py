"""Every public function of rubsim's plots and report modules documents each argument.

The same check as tests/signal (python-control's docstring test, STYLE.md): each parameter
is listed in the numpydoc ``Parameters`` section, and arguments and return are annotated.
"""

from __future__ import annotations

import importlib
import inspect
import re

import pytest

MODULES = (
    "rubsim.results.records",
    "rubsim.plots.figures",
    "rubsim.plots.spectra",
    "rubsim.plots.time_domain",
    "rubsim.report.symptoms",
    "rubsim.report.writer",
)


def _public_functions():
    for module_name in MODULES:
        module = importlib.import_module(module_name)
        for name, obj in vars(module).items():
            if inspect.isfunction(obj) and obj.__module__ == module_name and name[0] != "_":
                yield obj


def _documented(doc: str) -> set[str]:
    parts = re.split(r"\n\s*Parameters\n\s*-+\n", doc)
    if len(parts) < 2:
        return set()
    body = re.split(r"\n\s*(Returns|Yields|Raises|Notes|See Also)\n\s*-+\n", parts[1])[0]
    names: set[str] = set()
    for line in body.splitlines():
        match = re.match(r"^    (\w[\w, ]*?) :", line)
        if match:
            names.update(n.strip() for n in match.group(1).split(","))
    return names


@pytest.mark.parametrize("func", list(_public_functions()), ids=lambda f: f.__qualname__)
def test_public_arguments_documented_and_typed(func):
    sig = inspect.signature(func)
    missing = set(sig.parameters) - _documented(func.__doc__ or "")
    assert not missing, f"{func.__name__}: undocumented {sorted(missing)}"
    assert all(p.annotation is not inspect.Parameter.empty for p in sig.parameters.values())
    assert sig.return_annotation is not inspect.Signature.empty
