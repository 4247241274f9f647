"""Scale a rotor's mass and stiffness by one factor, keeping its natural frequencies and geometry.

The rotor's mass is rarely published, its natural frequencies often are. Multiplying every
mass and every stiffness of the rotor train by the same factor ``f`` leaves ``M^-1 K`` and
therefore every natural frequency and mode shape unchanged, and keeps every dimension: only
the ratio of external forces (unbalance, contact) to the rotor's inertia changes. The factor
is applied, in SI through the schema, to

* every material's density ``rho`` and moduli ``E``, ``G`` (shaft and disks from geometry:
  ``M`` and ``K`` of the beams, gyroscopic ``G`` all scale by ``f``);
* disks given by ``mass``, ``Id``, ``Ip``, or by geometry with a ``density``;
* flexible couplings: torsional, lateral and angular stiffness and the torsional damping;
* bearings: ``constant`` and ``table`` coefficients; ``short_journal`` *viscosity* (and an
  explicit ``load``). The static load (``"auto"``, from the weight) scales with ``f``, so the
  Sommerfeld number ``S = mu N L D (R/c)^2 / W`` -- hence the static eccentricity -- is
  unchanged, while the film coefficients, ``K ~ W/c`` and ``C ~ W/(c Omega)`` at that
  eccentricity, scale by ``f`` (short-bearing theory: Ocvirk 1952; Friswell et al. 2010,
  *Dynamics of Rotating Machines*, sec. 5.5);
* pedestal masses, stiffnesses and damping.

Rayleigh damping ``C = alpha M + beta K`` follows by itself (``alpha``, ``beta`` unchanged) and the
static sag ``K^-1 W`` is unchanged. Not scaled: the seal-ring housing (a separate body with its
own published frequencies), the contact (clearance, stiffness, friction), the unbalance and
gravity -- these are what the rotor's weight is compared with.
"""

from __future__ import annotations

from typing import Any

from rubsim.calibrate.frequencies import CalibrationError, get_path, set_path
from rubsim.config.bearing_types import BEARING_TYPES
from rubsim.config.loader import parse_rig

__all__ = ["MASS_STIFFNESS_SCALE", "scale_mass_stiffness", "scaled_paths"]

#: Parameter path of the mass/stiffness scale in :func:`rubsim.calibrate.calibrate_response`.
MASS_STIFFNESS_SCALE = "@mass_stiffness_scale"

_COUPLING_FIELDS = ("torsional_stiffness", "lateral_stiffness", "bending_stiffness",
                    "torsional_damping")
_PEDESTAL_FIELDS = ("mass", "kx", "ky", "cx", "cy")


def scaled_paths(data: dict) -> list[str]:
    """Rig-file paths (list entries from 1) that the mass/stiffness scale multiplies.

    Parameters
    ----------
    data : dict
        Raw rig-file table.

    Returns
    -------
    list of str
        Scalar paths; a bearing table's coefficient lists are given as ``...table.kxx.3``.
    """
    spec = parse_rig(data, "rig file to scale")
    paths: list[str] = []
    for i, _ in enumerate(spec.materials, 1):
        paths += [f"materials.{i}.{k}" for k in ("rho", "E", "G")]
    for i, sec in enumerate(spec.shaft, 1):
        if sec.type == "coupling":
            paths += [f"shaft.{i}.{k}" for k in _COUPLING_FIELDS]
    for i, d in enumerate(spec.disks, 1):
        if d.kind == "torsion":
            paths.append(f"disks.{i}.Ip")
        elif d.mass is not None:
            paths += [f"disks.{i}.{k}" for k in ("mass", "Id", "Ip")]
        elif d.density is not None:
            paths.append(f"disks.{i}.density")
    for i, b in enumerate(spec.bearings, 1):
        paths += [f"bearings.{i}.{k}" for k in BEARING_TYPES[b.type].scaled(b)]
        if b.pedestal is not None:
            paths += [f"bearings.{i}.pedestal.{k}" for k in _PEDESTAL_FIELDS]
    return paths


def _present(data: dict, path: str) -> bool:
    try:
        get_path(data, path)
    except CalibrationError:
        return False
    return True


def scale_mass_stiffness(data: dict, factor: float) -> dict:
    """A copy of a rig-file table with the rotor's masses and stiffnesses times ``factor``.

    Parameters
    ----------
    data : dict
        Raw rig-file table (values may carry units); not modified.
    factor : float
        Scale ``f > 0`` (dimensionless). ``f < 1`` is a lighter rotor with the same natural
        frequencies.

    Returns
    -------
    dict
        The scaled table, validated by the schema; scaled fields are plain SI numbers.

    Raises
    ------
    CalibrationError
        If ``factor`` is not a positive finite number.
    """
    if not (factor > 0.0 and factor < float("inf")):
        raise CalibrationError(f"{MASS_STIFFNESS_SCALE}: factor must be > 0, got {factor!r}")
    spec = parse_rig(data, "rig file to scale")
    out = data
    for path in scaled_paths(data):
        value: Any = get_path(spec, path)
        if not _present(data, path) and value == 0.0:
            continue  # a coefficient left at its default 0 stays absent
        out = set_path(out, path, float(value) * factor)
    parse_rig(out, "scaled rig file")
    return out
