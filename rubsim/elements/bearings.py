"""Linearised bearing coefficients: springs, tables, pins and short oil-film journal bearings.

The models live in :mod:`rubsim.elements.bearing_models` (the contract, constant, table,
pinned) and :mod:`rubsim.elements.short_journal` (short-bearing theory); this module gathers
them under one name. The rig-file bearing types are registered in
:mod:`rubsim.config.bearing_types`.
"""

from __future__ import annotations

from rubsim.elements.bearing_models import (
    COEFFICIENT_NAMES,
    BearingModel,
    BearingTableRangeWarning,
    ConstantBearing,
    PinnedSupport,
    TabulatedBearing,
)
from rubsim.elements.short_journal import (
    ECCENTRICITY_WARNING_LIMIT,
    SHORT_BEARING_LD_LIMIT,
    ShortBearingValidityWarning,
    ShortJournalBearing,
    short_bearing_dimensionless_coefficients,
    short_bearing_eccentricity,
)

__all__ = [
    "COEFFICIENT_NAMES",
    "ECCENTRICITY_WARNING_LIMIT",
    "SHORT_BEARING_LD_LIMIT",
    "BearingModel",
    "BearingTableRangeWarning",
    "ConstantBearing",
    "PinnedSupport",
    "ShortBearingValidityWarning",
    "ShortJournalBearing",
    "TabulatedBearing",
    "short_bearing_dimensionless_coefficients",
    "short_bearing_eccentricity",
]
