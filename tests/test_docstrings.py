"""numpydoc validation of every public module, class, function and method of rubsim.

Replaces the regex checks that tests/signal and tests/plots carried (each with a copy of the
same parsing code): :func:`numpydoc.validate.validate` runs on every public object of every
public module (no leading underscore in the dotted path), and every error it reports fails,
except the checks in :data:`IGNORED`, which the house style (STYLE.md: short numpydoc
docstrings, units of every physical argument) does not ask for:

- ``ES01`` no extended summary, ``EX01`` no Examples section, ``SA01`` no See Also section:
  a short docstring is the house style;
- ``RT01`` no Returns section and ``RT03`` a return without a description: a one-line
  docstring that says what comes back ("Unique key ``name_probe``") is enough;
- ``PR07`` a parameter without a description: ``result : CampbellResult`` says it all;
- ``SS05`` "summary starts with a verb in the third person": a heuristic (first word ending
  in "s") that misfires on the house style's noun-phrase summaries ("Samples of the settled
  record ...", "Instantaneous speed ...").

Dataclasses document their fields under ``Attributes`` (the house style), so for a class the
parameters of its signature may be listed under ``Attributes`` as well as ``Parameters``.

Modules written before this check still carry docstring debt, recorded per object and
check in tests/docstring_debt.txt: the test fails on any error not recorded there (new code
is checked in full), and the list only shrinks (``RUBSIM_DOCSTRING_DEBT=write`` rewrites it
after fixing some).
"""

from __future__ import annotations

import importlib
import inspect
import os
import pkgutil
import warnings
from pathlib import Path

import pytest

numpydoc_validate = pytest.importorskip("numpydoc.validate")

import rubsim  # noqa: E402

IGNORED = frozenset({"ES01", "EX01", "SA01", "RT01", "RT03", "PR07", "SS05"})
DEBT_FILE = Path(__file__).with_name("docstring_debt.txt")


def public_modules() -> list[str]:
    """Dotted names of rubsim's public modules (no component starting with "_")."""
    names = ["rubsim"]
    for info in pkgutil.walk_packages(rubsim.__path__, "rubsim."):
        if not any(part.startswith("_") for part in info.name.split(".")[1:]):
            names.append(info.name)
    return sorted(names)


def public_objects(module_name: str) -> list[str]:
    """The module and its own public functions, classes, methods and properties."""
    module = importlib.import_module(module_name)
    out = [module_name]
    for name, obj in vars(module).items():
        if name.startswith("_") or getattr(obj, "__module__", None) != module_name:
            continue
        if inspect.isfunction(obj):
            out.append(f"{module_name}.{name}")
        elif inspect.isclass(obj):
            out.append(f"{module_name}.{name}")
            for attr, member in vars(obj).items():
                if not attr.startswith("_") and (
                    inspect.isfunction(member) or isinstance(member, property)
                ):
                    out.append(f"{module_name}.{name}.{attr}")
    return out


class _Validator(numpydoc_validate.Validator):
    """numpydoc's validator, by name; a module with no def or class in it is readable too."""

    def __init__(self, obj_name: str):
        obj = numpydoc_validate.Validator._load_obj(obj_name)
        super().__init__(numpydoc_validate.get_doc_object(obj))

    @property
    def source_file_def_line(self):
        try:
            return super().source_file_def_line
        except StopIteration:  # numpydoc 1.11 looks for a def line in a module's source
            return None


def errors_of(name: str) -> list[tuple[str, str]]:
    """(code, message) of the numpydoc errors of one object, house rules applied."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # "Unknown section" is reported as GL06/GL07 too
        result = numpydoc_validate.validate(name, validator_cls=_Validator)
    errors = [(c, m) for c, m in result["errors"] if c not in IGNORED]
    obj = numpydoc_validate.Validator._load_obj(name)
    if inspect.isclass(obj) and any(c in ("PR01", "PR02") for c, _ in errors):
        doc = numpydoc_validate.Validator(numpydoc_validate.get_doc_object(obj))
        documented = set(doc._doc_parameters(["Parameters", "Attributes", "Other Parameters"]))
        missing = [p for p in doc.signature_parameters if p.lstrip("*") not in documented]
        unknown = [p for p in doc.doc_parameters if p not in doc.signature_parameters]
        errors = [(c, m) for c, m in errors if c not in ("PR01", "PR02")]
        if missing:
            errors.append(("PR01", f"Parameters {missing} not documented"))
        if unknown:
            errors.append(("PR02", f"Unknown parameters {unknown}"))
    return errors


def _all_errors() -> dict[str, set[str]]:
    found: dict[str, set[str]] = {}
    for module_name in public_modules():
        for name in public_objects(module_name):
            codes = {code for code, _ in errors_of(name)}
            if codes:
                found[name] = codes
    return found


def _read_debt() -> dict[str, set[str]]:
    debt: dict[str, set[str]] = {}
    if DEBT_FILE.exists():
        for line in DEBT_FILE.read_text(encoding="utf-8").splitlines():
            if line.strip() and not line.startswith("#"):
                name, codes = line.split()
                debt[name] = set(codes.split(","))
    return debt


def _write_debt(found: dict[str, set[str]]) -> None:
    lines = ["# Docstring debt: numpydoc errors (tests/test_docstrings.py) of code written before",
             "# the check, one object per line with its error codes. Only ever remove lines."]
    lines += [f"{name} {','.join(sorted(codes))}" for name, codes in sorted(found.items())]
    DEBT_FILE.write_text("\n".join(lines) + "\n", encoding="utf-8")


def test_every_public_object_passes_numpydoc_validation():
    found = _all_errors()
    if os.environ.get("RUBSIM_DOCSTRING_DEBT") == "write":
        _write_debt(found)
    debt = _read_debt()
    new = {name: codes - debt.get(name, set()) for name, codes in found.items()}
    new = {name: codes for name, codes in new.items() if codes}
    report = []
    for name, codes in sorted(new.items()):
        messages = [f"{c} {m}" for c, m in errors_of(name) if c in codes]
        report.append(f"{name}: " + "; ".join(messages))
    assert not new, (
        "numpydoc errors: fix the docstrings (code written before this check landed may be "
        "recorded instead: RUBSIM_DOCSTRING_DEBT=write python -m pytest tests/test_docstrings.py)"
        ":\n" + "\n".join(report)
    )


def test_the_clean_areas_carry_no_debt():
    """The signal, plots, report and results modules, units and the JSON helper are clean."""
    listed = [name for name in _read_debt() if name.startswith(TYPED_MODULES)]
    assert not listed, f"docstring debt listed in clean areas: {listed}"


TYPED_MODULES = ("rubsim.signal", "rubsim.plots", "rubsim.report", "rubsim.results",
                 "rubsim.units", "rubsim.jsonable")


def _typed_functions():
    for module_name in public_modules():
        if module_name.startswith(TYPED_MODULES):
            module = importlib.import_module(module_name)
            for name, obj in vars(module).items():
                if inspect.isfunction(obj) and obj.__module__ == module_name and name[0] != "_":
                    yield obj


@pytest.mark.parametrize("func", list(_typed_functions()), ids=lambda f: f"{f.__module__}.{f.__name__}")
def test_public_functions_are_typed(func):
    """Every argument and the return of the public functions there carry type hints (the
    assertion of the regex docstring tests this file replaces)."""
    sig = inspect.signature(func)
    assert all(p.annotation is not inspect.Parameter.empty for p in sig.parameters.values())
    assert sig.return_annotation is not inspect.Signature.empty


def test_the_validation_can_fail():
    """A function with an undocumented argument and a missing docstring are reported."""

    def undocumented(a: int, b: int) -> int:
        """Add two numbers.

        Parameters
        ----------
        a : int
            First.
        """
        return a + b

    import types

    module = types.ModuleType("rubsim_docstring_probe")
    module.undocumented = undocumented
    undocumented.__module__ = module.__name__
    import sys

    sys.modules[module.__name__] = module
    try:
        codes = {code for code, _ in errors_of("rubsim_docstring_probe.undocumented")}
    finally:
        del sys.modules[module.__name__]
    assert "PR01" in codes
