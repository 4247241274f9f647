"""Calibrate a rig file to what was measured on the machine (or published about it).

Two kinds of measurements, one parameter language (dotted rig-file paths, list entries from 1,
bounds in SI, searched on log-parameters, every trial validated by the schema):

* natural frequencies -- :func:`calibrate` with :class:`Target` (torsional, lateral, housing
  families; :mod:`rubsim.calibrate.frequencies`);
* responses of short constant-speed rub runs -- :func:`calibrate_response` with
  :class:`ResponseTarget` (probe RMS, contacts per rubbing arc, force ratio, orbit ratio with /
  without rub, settling time) and, in the same fit, :class:`Target` frequencies
  (:mod:`rubsim.calibrate.fit`, :mod:`rubsim.calibrate.response`).

:data:`MASS_STIFFNESS_SCALE` is a parameter that multiplies every mass and stiffness of the
rotor train by one factor, keeping the natural frequencies and the geometry
(:mod:`rubsim.calibrate.scale`).

Example: fit the contact stiffness and the rotor's mass scale of your own rig file to two
housing RMS values you measured::

    from rubsim.calibrate import (MASS_STIFFNESS_SCALE, ParameterSpec, ResponseTarget,
                                  RunPlan, calibrate_response, read_rig_table)

    data = read_rig_table("my_rig.toml")
    fit = calibrate_response(
        data,
        [ParameterSpec("contact.stiffness", 1e6, 1e8),
         ParameterSpec(MASS_STIFFNESS_SCALE, 0.2, 2.0, "mass/stiffness scale")],
        [ResponseTarget("rms", 700, 0.14e-6, probe="housing.x"),
         ResponseTarget("rms", 1500, 0.71e-6, probe="housing.x")],
        RunPlan(duration=2.0, settle=1.0), budget=40)
    print(fit.report_markdown())
"""

from rubsim.calibrate.fit import (
    ResponseCalibration,
    RunPlan,
    calibrate_response,
    evaluate_targets,
    read_rig_table,
)
from rubsim.calibrate.frequencies import (
    KINDS,
    RPM,
    CalibrationError,
    CalibrationResult,
    ParameterSpec,
    Target,
    achieved_frequencies,
    calibrate,
    get_path,
    mode_frequencies,
    set_path,
)
from rubsim.calibrate.response import RESPONSE_KINDS, ResponseTarget, settling_time
from rubsim.calibrate.scale import MASS_STIFFNESS_SCALE, scale_mass_stiffness

__all__ = [
    "KINDS",
    "MASS_STIFFNESS_SCALE",
    "RESPONSE_KINDS",
    "RPM",
    "CalibrationError",
    "CalibrationResult",
    "ParameterSpec",
    "ResponseCalibration",
    "ResponseTarget",
    "RunPlan",
    "Target",
    "achieved_frequencies",
    "calibrate",
    "calibrate_response",
    "evaluate_targets",
    "get_path",
    "mode_frequencies",
    "read_rig_table",
    "scale_mass_stiffness",
    "set_path",
]
