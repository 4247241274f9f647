"""Rotor-to-stator rub simulation and diagnostics (rubsim).

Axis convention (see ``docs/conventions.md``): z along the shaft from the drive end, x
horizontal, y vertical upwards, spin about +z.
"""

__version__ = "0.1.0"
