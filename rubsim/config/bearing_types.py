"""The bearing types a rig file can name (``[[bearings]] type = ...``): one registry.

Each type is one entry of :data:`BEARING_TYPES`: its rig-file table (a pydantic model whose
``type`` field is the tag of the schema's discriminated union) and the function that builds
its :class:`rubsim.elements.bearing_models.BearingModel` from the validated table (SI) and
the static load on the journal. Adding a type is a model class in ``rubsim/elements/`` and an
entry here (docs/extending.md).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Annotated, Literal, Union

import numpy as np
from pydantic import Discriminator, Tag, model_validator

from rubsim.config import limits as lim
from rubsim.config.fields import (
    BearingClearance,
    CrossDamping,
    CrossStiffness,
    DampingValue,
    Diameter,
    DirectStiffness,
    Length,
    LoadOrAuto,
    Mass,
    NodeRef,
    SpeedRpm,
    Stiffness,
    Strict,
    Viscosity,
)
from rubsim.config.units import parse_quantity
from rubsim.elements.bearing_models import (
    COEFFICIENT_NAMES,
    BearingModel,
    ConstantBearing,
    PinnedSupport,
    TabulatedBearing,
)
from rubsim.elements.short_journal import ShortJournalBearing

#: The type of a ``[[bearings]]`` table without ``type``.
DEFAULT_BEARING_TYPE = "short_journal"


class PedestalSection(Strict):
    """``[bearings.pedestal]``: a lumped 2-DOF support mass under the bearing."""

    mass: Mass
    kx: Stiffness
    ky: Stiffness
    cx: DampingValue = 0.0
    cy: DampingValue = 0.0


class BearingBase(Strict):
    """Fields every bearing type has: where it is, its name, its pedestal."""

    node: NodeRef
    name: str = ""
    pedestal: PedestalSection | None = None


class ConstantBearingSection(BearingBase):
    """``type = "constant"``: a speed-independent spring-damper."""

    type: Literal["constant"]
    kxx: DirectStiffness = 0.0
    kxy: CrossStiffness = 0.0
    kyx: CrossStiffness = 0.0
    kyy: DirectStiffness = 0.0
    cxx: DampingValue = 0.0
    cxy: CrossDamping = 0.0
    cyx: CrossDamping = 0.0
    cyy: DampingValue = 0.0


class BearingTable(Strict):
    """``[bearings.table]``: the eight coefficients against speed."""

    speeds_rpm: list[SpeedRpm]
    kxx: list[DirectStiffness]
    kxy: list[CrossStiffness]
    kyx: list[CrossStiffness]
    kyy: list[DirectStiffness]
    cxx: list[DampingValue]
    cxy: list[CrossDamping]
    cyx: list[CrossDamping]
    cyy: list[DampingValue]
    extrapolate: Literal["error", "hold"] = "error"

    @model_validator(mode="after")
    def _shape(self):
        n = len(self.speeds_rpm)
        if n < 2:
            raise ValueError("a bearing table needs at least two speeds")
        if any(b <= a for a, b in zip(self.speeds_rpm, self.speeds_rpm[1:])):
            raise ValueError("speeds_rpm must be strictly increasing")
        for name in COEFFICIENT_NAMES:
            if len(getattr(self, name)) != n:
                raise ValueError(f"{name} has {len(getattr(self, name))} values, expected {n}")
        return self


class TableBearingSection(BearingBase):
    """``type = "table"``: coefficients tabulated against speed (``[bearings.table]``)."""

    type: Literal["table"]
    table: BearingTable | None = None

    @model_validator(mode="after")
    def _complete(self):
        if self.table is None:
            raise ValueError("a bearing of type 'table' needs a [bearings.table]")
        return self


class ShortJournalSection(BearingBase):
    """``type = "short_journal"`` (the default): a plain oil-film journal, short-bearing
    theory; ``load = "auto"`` takes the static load from the weight."""

    type: Literal["short_journal"] = "short_journal"
    diameter: Diameter | None = None
    length: Length | None = None
    radial_clearance: BearingClearance | None = None
    viscosity: Viscosity | None = None
    load: LoadOrAuto = "auto"

    @model_validator(mode="after")
    def _complete(self):
        missing = [
            f
            for f in ("diameter", "length", "radial_clearance", "viscosity")
            if getattr(self, f) is None
        ]
        if missing:
            raise ValueError(f"a short_journal bearing needs {', '.join(missing)}")
        if self.radial_clearance >= 0.1 * self.diameter / 2:
            raise ValueError(
                f"radial_clearance {lim.fmt(self.radial_clearance)} m is not below a tenth of "
                f"the journal radius ({lim.fmt(self.diameter / 2)} m): an oil film has "
                "c/R of about 1e-3; bare numbers are SI metres (write \"70 um\"?)"
            )
        return self


class PinnedSection(BearingBase):
    """``type = "pinned"``: a simple support, the journal's x and y held (a constraint)."""

    type: Literal["pinned"]

    @model_validator(mode="after")
    def _ground(self):
        if self.pedestal is not None:
            raise ValueError("a pinned support holds the journal to ground: no pedestal")
        return self


@dataclass(frozen=True)
class BearingType:
    """One rig-file bearing type.

    Attributes
    ----------
    section : type
        Its rig-file table (pydantic model with a ``type`` literal).
    build : callable
        ``build(section, load) -> BearingModel``; ``load`` the static load on the journal, N
        (the section's own ``load``, or the weight's share for ``load = "auto"``).
    static_load : callable
        ``static_load(section) -> float | "auto" | None``: the load the model needs
        (None: none).
    scaled : callable
        ``scaled(section) -> list of str``: the section's fields (dotted, list entries from
        1) that scale with the rotor's mass and stiffness (``rubsim.calibrate.scale``): its
        stiffness and damping, or what they follow from.
    """

    section: type[BearingBase]
    build: Callable[[BearingBase, float], BearingModel]
    static_load: Callable[[BearingBase], float | str | None] = lambda section: None
    scaled: Callable[[BearingBase], list[str]] = lambda section: []


def _table(t: BearingTable) -> TabulatedBearing:
    rpm = parse_quantity("1 rpm", "speed")
    return TabulatedBearing(
        np.asarray(t.speeds_rpm) * rpm,
        *(np.asarray(getattr(t, c)) for c in COEFFICIENT_NAMES),
        extrapolate=t.extrapolate,
    )


#: Every bearing type, by the name a rig file gives in ``type``.
BEARING_TYPES: dict[str, BearingType] = {
    "constant": BearingType(
        ConstantBearingSection,
        lambda b, load: ConstantBearing(*(getattr(b, c) for c in COEFFICIENT_NAMES)),
        scaled=lambda b: list(COEFFICIENT_NAMES),
    ),
    "table": BearingType(
        TableBearingSection,
        lambda b, load: _table(b.table),
        scaled=lambda b: [f"table.{k}.{j}" for k in COEFFICIENT_NAMES
                          for j in range(1, len(b.table.speeds_rpm) + 1)],
    ),
    "short_journal": BearingType(
        ShortJournalSection,
        lambda b, load: ShortJournalBearing(
            diameter=b.diameter,
            length=b.length,
            radial_clearance=b.radial_clearance,
            viscosity=b.viscosity,
            load=load,
        ),
        static_load=lambda b: b.load,
        # K ~ W/c, C ~ W/(c Omega) at an eccentricity set by eta/W: scale eta (and a given W)
        scaled=lambda b: ["viscosity"] + ([] if b.load == "auto" else ["load"]),
    ),
    "pinned": BearingType(PinnedSection, lambda b, load: PinnedSupport()),
}


def _bearing_kind(value) -> str:
    if isinstance(value, dict):
        return value.get("type", DEFAULT_BEARING_TYPE)
    return getattr(value, "type", DEFAULT_BEARING_TYPE)


def bearing_union():
    """The schema type of a ``[[bearings]]`` table: a union discriminated on ``type``."""
    members = tuple(Annotated[t.section, Tag(name)] for name, t in BEARING_TYPES.items())
    names = [repr(n) for n in BEARING_TYPES]
    expected = ", ".join(names[:-1]) + f" or {names[-1]}"
    return Annotated[
        Union[members],  # noqa: UP007 (a union built from the registry)
        Discriminator(
            _bearing_kind,
            custom_error_type="bearing_type",
            custom_error_message=f"Input should be {expected} (the bearing types)",
        ),
    ]
