"""The rig file schema (TOML), validated with pydantic before any computation.

Every physical field accepts a plain number in SI units or a string with an explicit unit
(``"50 mm"``, ``"1.2 MN/m"``, ``"700 rpm"``); see :mod:`rubsim.config.units`. Every number
must be finite and within the plausible range of its kind (:mod:`rubsim.config.limits`);
a bare number out of range is reported with the SI unit that was assumed. Nodes are
numbered from 1 (as in the seed paper) or named by a label from ``[labels]``; integers are
strict (``node = true`` or ``elements = 2.0`` are refused).
"""

from __future__ import annotations

import math
from typing import Annotated, Literal

from pydantic import (
    AfterValidator,
    BaseModel,
    BeforeValidator,
    ConfigDict,
    Discriminator,
    Field,
    PrivateAttr,
    StrictInt,
    Tag,
    model_validator,
)

from rubsim.config import limits as lim
from rubsim.config.units import _UNITS, parse_quantity


def _is_bare(raw) -> bool:
    """A number, or a string without a unit: read as SI."""
    return not isinstance(raw, str) or len(raw.strip().split(None, 1)) < 2


def _suggestion(raw, value: float, limit: lim.Limit) -> str:
    """For a bare number out of range, the unit that was assumed and one that would fit."""
    if not _is_bare(raw) or not limit.hint or limit.hint not in _UNITS:
        return ""
    scaled = value * _UNITS[limit.hint][1]
    if not limit.lo <= scaled <= limit.hi:
        return ""
    return f"; bare numbers are SI ({limit.unit}): write \"{lim.fmt(value)} {limit.hint}\"?"


def _q(dimension: str | None, limit: lim.Limit):
    """Parse a rig-file quantity to SI and check it is finite and within ``limit``.

    ``dimension`` None is a pure number (no unit accepted).
    """

    def parse(raw):
        if raw is None:
            return raw
        # pydantic turns ValueError (not TypeError) into a field error
        if isinstance(raw, bool):
            raise ValueError(f"expected a {limit.what}, got a boolean")  # noqa: TRY004
        if not isinstance(raw, (int, float, str)):
            raise ValueError(f"expected a {limit.what}, got {type(raw).__name__} {raw!r}")  # noqa: TRY004
        if dimension is None and not _is_bare(raw):
            raise ValueError(f"expected a plain number ({limit.what}), got {raw!r}")
        value = parse_quantity(raw, dimension or "number")
        why = limit.problem(value)
        if why is not None:
            raise ValueError(why + _suggestion(raw, value, limit))
        return value

    return BeforeValidator(parse)


def _node_ref(raw):
    if isinstance(raw, bool) or not isinstance(raw, (int, str)):
        raise ValueError(f"expected a node number (1, 2, ...) or a label, got {raw!r}")  # noqa: TRY004
    return raw


# One type per kind of field; the ranges are in rubsim.config.limits (one place).
Length = Annotated[float, _q("length", lim.LENGTH)]
Diameter = Annotated[float, _q("length", lim.DIAMETER)]
Bore = Annotated[float, _q("length", lim.BORE)]
Thickness = Annotated[float, _q("length", lim.THICKNESS)]
Offset = Annotated[float, _q("length", lim.OFFSET)]
Clearance = Annotated[float, _q("length", lim.CLEARANCE)]
BearingClearance = Annotated[float, _q("length", lim.BEARING_CLEARANCE)]
Mass = Annotated[float, _q("mass", lim.MASS)]
Inertia = Annotated[float, _q("inertia", lim.INERTIA)]
HousingInertia = Annotated[float, _q("inertia", lim.HOUSING_INERTIA)]
Modulus = Annotated[float, _q("pressure", lim.MODULUS)]
Density = Annotated[float, _q("density", lim.DENSITY)]
Load = Annotated[float, _q("force", lim.LOAD)]
Stiffness = Annotated[float, _q("stiffness", lim.STIFFNESS)]
def _zero_or_support(value: float) -> float:
    if 0 < value < lim.STIFFNESS.lo:
        raise ValueError(
            f"a direct stiffness is 0 (no support) or at least {lim.fmt(lim.STIFFNESS.lo)} N/m, "
            f"got {lim.fmt(value)} N/m"
        )
    return value


DirectStiffness = Annotated[
    float, _q("stiffness", lim.DIRECT_STIFFNESS), AfterValidator(_zero_or_support)
]
CrossStiffness = Annotated[float, _q("stiffness", lim.CROSS_STIFFNESS)]
Damping = Annotated[float, _q("damping", lim.DAMPING)]
CrossDamping = Annotated[float, _q("damping", lim.CROSS_DAMPING)]
Viscosity = Annotated[float, _q("viscosity", lim.VISCOSITY)]
Unbalance = Annotated[float, _q("unbalance", lim.UNBALANCE)]
Angle = Annotated[float, _q("angle", lim.ANGLE)]
Velocity = Annotated[float, _q("velocity", lim.REGULARISATION_VELOCITY)]
TorsionalStiffness = Annotated[float, _q("torsional_stiffness", lim.ANGULAR_STIFFNESS)]
TorsionalDamping = Annotated[float, _q("torsional_damping", lim.ANGULAR_DAMPING)]
FrequencyHz = Annotated[float, _q("frequency", lim.FREQUENCY_HZ)]
HousingStiffness = Annotated[float, _q(None, lim.HOUSING_STIFFNESS)]
HousingDamping = Annotated[float, _q(None, lim.HOUSING_DAMPING)]
DampingRatio = Annotated[float, _q(None, lim.DAMPING_RATIO)]
Friction = Annotated[float, _q(None, lim.FRICTION)]
ShearCoefficient = Annotated[float, _q(None, lim.SHEAR_COEFFICIENT)]
SpeedRpm = Annotated[float, _q(None, lim.SPEED_RPM)]
RayleighMass = Annotated[float, _q(None, lim.RAYLEIGH_MASS)]
RayleighStiffness = Annotated[float, _q(None, lim.RAYLEIGH_STIFFNESS)]
Gravity = Annotated[float, _q(None, lim.GRAVITY)]
NodeRef = Annotated[StrictInt | str, BeforeValidator(_node_ref)]


def _load_or_auto(raw):
    return raw if raw == "auto" else _q("force", lim.LOAD).func(raw)


def _ratio_or_six(raw):
    one = _q(None, lim.DAMPING_RATIO).func
    if isinstance(raw, list):
        if len(raw) != 6:
            raise ValueError(f"give one damping ratio or six (one per DOF), got {len(raw)}")
        return [one(z) for z in raw]
    return one(raw)


LoadOrAuto = Annotated[float | Literal["auto"], BeforeValidator(_load_or_auto)]
RatioOrSix = Annotated[float | list[float], BeforeValidator(_ratio_or_six)]
Elements = Annotated[StrictInt, Field(ge=lim.ELEMENTS[0], le=lim.ELEMENTS[1])]


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)


class RigInfo(_Strict):
    name: str
    description: str = ""


class MaterialSpec(_Strict):
    name: str
    E: Modulus
    G: Modulus
    rho: Density

    @model_validator(mode="after")
    def _poisson(self):
        nu = self.E / (2 * self.G) - 1
        lo, hi = lim.POISSON
        if not lo < nu < hi:
            raise ValueError(f"E and G imply Poisson's ratio {nu:.3f}, outside ({lo}, {hi})")
        return self


class ShaftSection(_Strict):
    type: Literal["beam"] = "beam"
    length: Length
    outer_diameter: Diameter
    inner_diameter: Bore = 0.0
    material: str
    elements: Elements = 1
    shear_coefficient: ShearCoefficient | None = None

    @model_validator(mode="after")
    def _bore(self):
        if self.inner_diameter >= self.outer_diameter:
            raise ValueError("inner_diameter must be smaller than outer_diameter")
        return self


class CouplingSection(_Strict):
    """A massless flexible coupling in the shaft line (one 'element' between two nodes)."""

    type: Literal["coupling"]
    length: Length
    torsional_stiffness: TorsionalStiffness
    lateral_stiffness: Stiffness
    bending_stiffness: TorsionalStiffness
    torsional_damping: TorsionalDamping = 0.0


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
    kind: Literal["disk", "drive"] = "disk"
    mass: Mass | None = None
    Id: Inertia | None = None
    Ip: Inertia | None = None
    outer_diameter: Diameter | None = None
    inner_diameter: Bore = 0.0
    thickness: Thickness | None = None
    density: Density | None = None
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
        # A rigid body's principal moments obey I3 <= I1 + I2 (Landau & Lifshitz, Mechanics,
        # 3rd ed., sec. 32: I1 + I2 - I3 = 2 sum m z^2 >= 0, z along axis 3). With I1 = I2 = Id
        # about diameters through the centre of mass and I3 = Ip: Ip <= 2 Id, with equality
        # for a flat disk of zero thickness.
        if direct and self.kind == "disk" and self.Ip > 2.0 * self.Id * (1 + 1e-9):
            raise ValueError(
                f"Ip = {lim.fmt(self.Ip)} kg m^2 exceeds 2 Id = {lim.fmt(2 * self.Id)} kg m^2, "
                "impossible for a rigid disk (Ip <= 2 Id); for a lumped drive-train inertia "
                "(a motor rotor) say kind = \"drive\""
            )
        if geom and self.kind == "drive":
            raise ValueError("a kind = \"drive\" inertia is given by mass, Id and Ip")
        if geom:
            if self.outer_diameter is None or self.thickness is None:
                raise ValueError("a disk given by geometry needs outer_diameter and thickness")
            if (self.density is None) == (self.material is None):
                raise ValueError("a disk given by geometry needs exactly one of density, material")
            if self.inner_diameter >= self.outer_diameter:
                raise ValueError("inner_diameter must be smaller than outer_diameter")
        return self


class PedestalSpec(_Strict):
    mass: Mass
    kx: Stiffness
    ky: Stiffness
    cx: Damping = 0.0
    cy: Damping = 0.0


_COEFFS = ("kxx", "kxy", "kyx", "kyy", "cxx", "cxy", "cyx", "cyy")


class BearingTable(_Strict):
    speeds_rpm: list[SpeedRpm]
    kxx: list[DirectStiffness]
    kxy: list[CrossStiffness]
    kyx: list[CrossStiffness]
    kyy: list[DirectStiffness]
    cxx: list[Damping]
    cxy: list[CrossDamping]
    cyx: list[CrossDamping]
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
    kxx: DirectStiffness = 0.0
    kxy: CrossStiffness = 0.0
    kyx: CrossStiffness = 0.0
    kyy: DirectStiffness = 0.0
    cxx: Damping = 0.0
    cxy: CrossDamping = 0.0
    cyx: CrossDamping = 0.0
    cyy: Damping = 0.0
    # table
    table: BearingTable | None = None
    # short journal
    diameter: Diameter | None = None
    length: Length | None = None
    radial_clearance: BearingClearance | None = None
    viscosity: Viscosity | None = None
    load: LoadOrAuto = "auto"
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
            if self.radial_clearance >= 0.1 * self.diameter / 2:
                raise ValueError(
                    f"radial_clearance {lim.fmt(self.radial_clearance)} m is not below a tenth of "
                    f"the journal radius ({lim.fmt(self.diameter / 2)} m): an oil film has "
                    "c/R of about 1e-3; bare numbers are SI metres (write \"70 um\"?)"
                )
        return self


class HousingSpec(_Strict):
    mass: Mass
    inertia: Annotated[list[HousingInertia], Field(min_length=3, max_length=3)]
    stiffness: Annotated[list[HousingStiffness], Field(min_length=6, max_length=6)] | None = None
    damping: Annotated[list[HousingDamping], Field(min_length=6, max_length=6)] | None = None
    damped_frequencies_hz: (
        Annotated[list[FrequencyHz], Field(min_length=6, max_length=6)] | None
    ) = None
    damping_ratio: RatioOrSix = 0.02
    offset: Annotated[list[Offset], Field(min_length=3, max_length=3)] = [0.0, 0.0, 0.0]

    @model_validator(mode="after")
    def _one_way(self):
        direct = self.stiffness is not None
        if direct == (self.damped_frequencies_hz is not None):
            raise ValueError("give either stiffness and damping, or damped_frequencies_hz")
        if direct and self.damping is None:
            raise ValueError("housing stiffness needs damping too (6 values)")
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
    clearance: Clearance
    stiffness: Stiffness
    friction: Friction = 0.3
    direction: Angle = 0.0
    arc: Annotated[list[Angle], Field(min_length=2, max_length=2)] = [-math.pi, math.pi]
    damping: Damping = 0.0
    rotor_diameter: Diameter | None = None
    regularisation_velocity: Velocity = 1e-3
    reference: Literal["static", "bearing_line"] = "static"
    offset: Annotated[list[Offset], Field(min_length=2, max_length=2)] = [0.0, 0.0]

    #: Whether ``clearance`` was a bare number (read as metres), for the loader's hints.
    _clearance_bare: bool = PrivateAttr(default=False)

    @model_validator(mode="wrap")
    @classmethod
    def _remember_bare_clearance(cls, data, handler):
        spec = handler(data)
        if isinstance(data, dict) and "clearance" in data:
            spec._clearance_bare = _is_bare(data["clearance"])
        return spec

    @model_validator(mode="after")
    def _arc(self):
        start, end = self.arc
        width, wide = end - start, lim.ARC_WIDTH
        if not wide.lo <= width <= wide.hi * (1 + 1e-12):
            raise ValueError(
                f"arc [{lim.fmt(start)}, {lim.fmt(end)}] rad has width {lim.fmt(width)} rad: it "
                f"must run from start to a larger end, {lim.fmt(math.degrees(wide.lo))} deg "
                "to one turn (2 pi) wide (a narrower or negative width would switch the rub "
                "off)"
            )
        return self


class StaticSpec(_Strict):
    """How the rotor carries its weight (the static state the dynamics start from).

    ``"film_equilibrium"``: each journal sits at its oil-film equilibrium and the weight is
    carried by the static bearing reactions; ``"linearised"``: the seed paper's eq. 25, the
    weight on the linearised film coefficients, ``x_s = K(Omega)^-1 W``.
    """

    state: Literal["film_equilibrium", "linearised"] = "film_equilibrium"


class UnbalanceSpec(_Strict):
    node: NodeRef
    me: Unbalance
    phase: Angle = 0.0


class DampingSpec(_Strict):
    rayleigh_mass: RayleighMass = 0.0
    rayleigh_stiffness: RayleighStiffness = 0.0
    internal: RayleighStiffness = 0.0


class RigFile(_Strict):
    """The whole rig file."""

    rig: RigInfo
    materials: Annotated[list[MaterialSpec], Field(min_length=1)]
    shaft: Annotated[list[Section], Field(min_length=1)]
    labels: dict[str, Annotated[StrictInt, Field(ge=1)]] = {}
    disks: list[DiskSpec] = []
    bearings: list[BearingSpec] = []
    housing: HousingSpec | None = None
    contact: ContactSpec | None = None
    unbalance: list[UnbalanceSpec] = []
    damping: DampingSpec = DampingSpec()
    static: StaticSpec = StaticSpec()
    gravity: Gravity = 9.81
    notes: dict[str, str] = {}

    @model_validator(mode="after")
    def _references(self):
        names = [m.name for m in self.materials]
        if len(set(names)) != len(names):
            raise ValueError("material names must be unique")
        for i, s in enumerate(self.shaft):
            if s.type == "beam" and s.material not in names:
                raise ValueError(f"shaft.{i + 1}.material: {s.material!r} is not in materials")
        for i, d in enumerate(self.disks):
            if d.material is not None and d.material not in names:
                raise ValueError(f"disks.{i + 1}.material: {d.material!r} is not in materials")
        n_nodes = sum(getattr(s, "elements", 1) for s in self.shaft) + 1
        for label, node in self.labels.items():
            if node > n_nodes:
                raise ValueError(f"labels.{label} = {node}: the shaft has nodes 1..{n_nodes}")
        refs = [(f"disks.{i + 1}.node", d.node) for i, d in enumerate(self.disks)]
        refs += [(f"bearings.{i + 1}.node", b.node) for i, b in enumerate(self.bearings)]
        refs += [(f"unbalance.{i + 1}.node", u.node) for i, u in enumerate(self.unbalance)]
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
