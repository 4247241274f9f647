"""The rig file schema (TOML), validated with pydantic before any computation.

Every physical field accepts a plain number in SI units or a string with an explicit unit
(``"50 mm"``, ``"1.2 MN/m"``, ``"700 rpm"``); see :mod:`rubsim.config.units`. Nodes are
numbered from 1 (as in the seed paper) or named by a label from ``[labels]``.
"""

from __future__ import annotations

import math
from typing import Annotated, Literal

from pydantic import (
    BaseModel,
    BeforeValidator,
    ConfigDict,
    Discriminator,
    Field,
    Tag,
    field_validator,
    model_validator,
)

from rubsim.config.units import parse_quantity


def _q(dimension: str):
    return BeforeValidator(lambda v: parse_quantity(v, dimension) if v is not None else v)


Length = Annotated[float, _q("length")]
Mass = Annotated[float, _q("mass")]
Inertia = Annotated[float, _q("inertia")]
Pressure = Annotated[float, _q("pressure")]
Density = Annotated[float, _q("density")]
Force = Annotated[float, _q("force")]
Stiffness = Annotated[float, _q("stiffness")]
Damping = Annotated[float, _q("damping")]
Viscosity = Annotated[float, _q("viscosity")]
Unbalance = Annotated[float, _q("unbalance")]
Angle = Annotated[float, _q("angle")]
Velocity = Annotated[float, _q("velocity")]
TorsionalStiffness = Annotated[float, _q("torsional_stiffness")]
TorsionalDamping = Annotated[float, _q("torsional_damping")]
NodeRef = int | str


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class RigInfo(_Strict):
    name: str
    description: str = ""


class MaterialSpec(_Strict):
    name: str
    E: Annotated[Pressure, Field(gt=0)]
    G: Annotated[Pressure, Field(gt=0)]
    rho: Annotated[Density, Field(gt=0)]

    @model_validator(mode="after")
    def _poisson(self):
        nu = self.E / (2 * self.G) - 1
        if not -1.0 < nu < 0.5:
            raise ValueError(f"E and G imply Poisson's ratio {nu:.3f}, outside (-1, 0.5)")
        return self


class ShaftSection(_Strict):
    type: Literal["beam"] = "beam"
    length: Annotated[Length, Field(gt=0)]
    outer_diameter: Annotated[Length, Field(gt=0)]
    inner_diameter: Annotated[Length, Field(ge=0)] = 0.0
    material: str
    elements: Annotated[int, Field(ge=1, le=1000)] = 1
    shear_coefficient: Annotated[float, Field(gt=0, le=1)] | None = None

    @model_validator(mode="after")
    def _bore(self):
        if self.inner_diameter >= self.outer_diameter:
            raise ValueError("inner_diameter must be smaller than outer_diameter")
        return self


class CouplingSection(_Strict):
    """A massless flexible coupling in the shaft line (one 'element' between two nodes)."""

    type: Literal["coupling"]
    length: Annotated[Length, Field(gt=0)]
    torsional_stiffness: Annotated[TorsionalStiffness, Field(gt=0)]
    lateral_stiffness: Annotated[Stiffness, Field(gt=0)]
    bending_stiffness: Annotated[TorsionalStiffness, Field(gt=0)]
    torsional_damping: Annotated[TorsionalDamping, Field(ge=0)] = 0.0


def _section_kind(value) -> str:
    if isinstance(value, dict):
        return value.get("type", "beam")
    return getattr(value, "type", "beam")


Section = Annotated[
    Annotated[ShaftSection, Tag("beam")] | Annotated[CouplingSection, Tag("coupling")],
    Discriminator(_section_kind),
]


class DiskSpec(_Strict):
    node: NodeRef
    name: str = ""
    mass: Annotated[Mass, Field(gt=0)] | None = None
    Id: Annotated[Inertia, Field(ge=0)] | None = None
    Ip: Annotated[Inertia, Field(ge=0)] | None = None
    outer_diameter: Annotated[Length, Field(gt=0)] | None = None
    inner_diameter: Annotated[Length, Field(ge=0)] = 0.0
    thickness: Annotated[Length, Field(gt=0)] | None = None
    density: Annotated[Density, Field(gt=0)] | None = None
    material: str | None = None

    @model_validator(mode="after")
    def _one_way(self):
        direct = self.mass is not None
        geom = self.outer_diameter is not None or self.thickness is not None
        if direct == geom:
            raise ValueError(
                "give either mass, Id and Ip, or outer_diameter, thickness and a material "
                "or density"
            )
        if direct and (self.Id is None or self.Ip is None):
            raise ValueError("a disk given by its mass also needs Id and Ip")
        if geom:
            if self.outer_diameter is None or self.thickness is None:
                raise ValueError("a disk given by geometry needs outer_diameter and thickness")
            if (self.density is None) == (self.material is None):
                raise ValueError("a disk given by geometry needs exactly one of density, material")
            if self.inner_diameter >= self.outer_diameter:
                raise ValueError("inner_diameter must be smaller than outer_diameter")
        return self


class PedestalSpec(_Strict):
    mass: Annotated[Mass, Field(gt=0)]
    kx: Annotated[Stiffness, Field(gt=0)]
    ky: Annotated[Stiffness, Field(gt=0)]
    cx: Annotated[Damping, Field(ge=0)] = 0.0
    cy: Annotated[Damping, Field(ge=0)] = 0.0


_COEFFS = ("kxx", "kxy", "kyx", "kyy", "cxx", "cxy", "cyx", "cyy")


class BearingTable(_Strict):
    speeds_rpm: list[float]
    kxx: list[Stiffness]
    kxy: list[Stiffness]
    kyx: list[Stiffness]
    kyy: list[Stiffness]
    cxx: list[Damping]
    cxy: list[Damping]
    cyx: list[Damping]
    cyy: list[Damping]
    extrapolate: Literal["error", "hold"] = "error"

    @model_validator(mode="after")
    def _shape(self):
        n = len(self.speeds_rpm)
        if n < 2:
            raise ValueError("a bearing table needs at least two speeds")
        if any(b <= a for a, b in zip(self.speeds_rpm, self.speeds_rpm[1:])):
            raise ValueError("speeds_rpm must be strictly increasing")
        for name in _COEFFS:
            if len(getattr(self, name)) != n:
                raise ValueError(f"{name} has {len(getattr(self, name))} values, expected {n}")
        return self


class BearingSpec(_Strict):
    node: NodeRef
    name: str = ""
    type: Literal["constant", "table", "short_journal"] = "short_journal"
    # constant
    kxx: Stiffness = 0.0
    kxy: Stiffness = 0.0
    kyx: Stiffness = 0.0
    kyy: Stiffness = 0.0
    cxx: Damping = 0.0
    cxy: Damping = 0.0
    cyx: Damping = 0.0
    cyy: Damping = 0.0
    # table
    table: BearingTable | None = None
    # short journal
    diameter: Annotated[Length, Field(gt=0)] | None = None
    length: Annotated[Length, Field(gt=0)] | None = None
    radial_clearance: Annotated[Length, Field(gt=0)] | None = None
    viscosity: Annotated[Viscosity, Field(gt=0)] | None = None
    load: Annotated[Force, Field(gt=0)] | Literal["auto"] = "auto"
    pedestal: PedestalSpec | None = None

    @model_validator(mode="after")
    def _complete(self):
        if self.type == "table" and self.table is None:
            raise ValueError("a bearing of type 'table' needs a [bearings.table]")
        if self.type == "short_journal":
            missing = [
                f
                for f in ("diameter", "length", "radial_clearance", "viscosity")
                if getattr(self, f) is None
            ]
            if missing:
                raise ValueError(f"a short_journal bearing needs {', '.join(missing)}")
        if self.type == "constant" and self.kxx <= 0 and self.kyy <= 0:
            raise ValueError("a constant bearing needs kxx > 0 or kyy > 0")
        return self


class HousingSpec(_Strict):
    mass: Annotated[Mass, Field(gt=0)]
    inertia: Annotated[list[Inertia], Field(min_length=3, max_length=3)]
    stiffness: Annotated[list[float], Field(min_length=6, max_length=6)] | None = None
    damping: Annotated[list[float], Field(min_length=6, max_length=6)] | None = None
    damped_frequencies_hz: Annotated[list[float], Field(min_length=6, max_length=6)] | None = None
    damping_ratio: float | Annotated[list[float], Field(min_length=6, max_length=6)] = 0.02
    offset: Annotated[list[Length], Field(min_length=3, max_length=3)] = [0.0, 0.0, 0.0]

    @model_validator(mode="after")
    def _one_way(self):
        direct = self.stiffness is not None
        if direct == (self.damped_frequencies_hz is not None):
            raise ValueError("give either stiffness and damping, or damped_frequencies_hz")
        if direct and self.damping is None:
            raise ValueError("housing stiffness needs damping too (6 values)")
        if any(i <= 0 for i in self.inertia):
            raise ValueError("inertia values must be > 0")
        vals = self.stiffness if direct else self.damped_frequencies_hz
        if any(v <= 0 for v in vals):
            raise ValueError("stiffness / frequencies must be > 0")
        ratios = self.damping_ratio if isinstance(self.damping_ratio, list) else [
            self.damping_ratio
        ]
        if any(not 0 <= z < 1 for z in ratios):
            raise ValueError("damping_ratio must be in [0, 1)")
        return self


class ContactSpec(_Strict):
    """The rub contact: seal geometry, placement and law.

    The seal centre sits at ``offset`` (x, y) from ``reference``, both taken at static
    equilibrium (see docs/seal.md): ``"static"``, the rotor's static position at the seal
    node (the default: the gap is ``clearance`` in every direction at rest), or
    ``"bearing_line"``, the straight line through the bearing centres. A clearance <= 0 is a
    preload (the seal interferes with the rotor at rest).
    """

    node: NodeRef
    kind: Literal["point", "arc", "annular"] = "point"
    clearance: Length
    stiffness: Annotated[Stiffness, Field(gt=0)]
    friction: Annotated[float, Field(ge=0, le=2)] = 0.3
    direction: Angle = 0.0
    arc: Annotated[list[Angle], Field(min_length=2, max_length=2)] = [-math.pi, math.pi]
    damping: Annotated[Damping, Field(ge=0)] = 0.0
    rotor_diameter: Annotated[Length, Field(gt=0)] | None = None
    regularisation_velocity: Annotated[Velocity, Field(gt=0)] = 1e-3
    reference: Literal["static", "bearing_line"] = "static"
    offset: Annotated[list[Length], Field(min_length=2, max_length=2)] = [0.0, 0.0]

    @field_validator("clearance")
    @classmethod
    def _finite_clearance(cls, value: float) -> float:
        if not math.isfinite(value):
            raise ValueError("must be a finite length (0 or negative is a preload)")
        return value

    @field_validator("offset")
    @classmethod
    def _finite_offset(cls, value: list[float]) -> list[float]:
        if not all(math.isfinite(v) for v in value):
            raise ValueError("must be two finite lengths (x, y) of the seal centre")
        return value


class StaticSpec(_Strict):
    """How the rotor carries its weight (the static state the dynamics start from).

    ``"film_equilibrium"``: each journal sits at its oil-film equilibrium and the weight is
    carried by the static bearing reactions; ``"linearised"``: the seed paper's eq. 25, the
    weight on the linearised film coefficients, ``x_s = K(Omega)^-1 W``.
    """

    state: Literal["film_equilibrium", "linearised"] = "film_equilibrium"


class UnbalanceSpec(_Strict):
    node: NodeRef
    me: Annotated[Unbalance, Field(gt=0)]
    phase: Angle = 0.0


class DampingSpec(_Strict):
    rayleigh_mass: Annotated[float, Field(ge=0)] = 0.0
    rayleigh_stiffness: Annotated[float, Field(ge=0)] = 0.0
    internal: Annotated[float, Field(ge=0)] = 0.0


class RigFile(_Strict):
    """The whole rig file."""

    rig: RigInfo
    materials: Annotated[list[MaterialSpec], Field(min_length=1)]
    shaft: Annotated[list[Section], Field(min_length=1)]
    labels: dict[str, Annotated[int, Field(ge=1)]] = {}
    disks: list[DiskSpec] = []
    bearings: list[BearingSpec] = []
    housing: HousingSpec | None = None
    contact: ContactSpec | None = None
    unbalance: list[UnbalanceSpec] = []
    damping: DampingSpec = DampingSpec()
    static: StaticSpec = StaticSpec()
    gravity: Annotated[float, Field(ge=0)] = 9.81
    notes: dict[str, str] = {}

    @model_validator(mode="after")
    def _references(self):
        names = [m.name for m in self.materials]
        if len(set(names)) != len(names):
            raise ValueError("material names must be unique")
        for i, s in enumerate(self.shaft):
            if s.type == "beam" and s.material not in names:
                raise ValueError(f"shaft[{i + 1}].material {s.material!r} is not in materials")
        for i, d in enumerate(self.disks):
            if d.material is not None and d.material not in names:
                raise ValueError(f"disks[{i + 1}].material {d.material!r} is not in materials")
        n_nodes = sum(getattr(s, "elements", 1) for s in self.shaft) + 1
        for label, node in self.labels.items():
            if node > n_nodes:
                raise ValueError(f"labels.{label} = {node}: the shaft has nodes 1..{n_nodes}")
        refs = [(f"disks[{i + 1}].node", d.node) for i, d in enumerate(self.disks)]
        refs += [(f"bearings[{i + 1}].node", b.node) for i, b in enumerate(self.bearings)]
        refs += [(f"unbalance[{i + 1}].node", u.node) for i, u in enumerate(self.unbalance)]
        if self.contact is not None:
            refs.append(("contact.node", self.contact.node))
        for where, ref in refs:
            if isinstance(ref, str) and ref not in self.labels:
                raise ValueError(f"{where} = {ref!r} is not a label in [labels]")
            if isinstance(ref, int) and not 1 <= ref <= n_nodes:
                raise ValueError(f"{where} = {ref}: the shaft has nodes 1..{n_nodes}")
        if self.contact is not None and self.housing is None:
            raise ValueError("a contact needs a [housing] (the seal-ring holder)")
        return self
