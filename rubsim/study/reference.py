"""What the seed paper publishes about its simulations of the MODAROT rig.

Bachschmid, Pennacchi et al., "Theoretical model results of rub in real rotating machinery"
(the seed paper in ``shared/seeds``), section "Simulation results"; collected in
``shared/reference/modarot.md``.
"""

from __future__ import annotations

#: Speeds simulated by the paper, rpm: below, near and above the first critical speed.
SPEEDS_RPM: tuple[float, ...] = (700.0, 1090.0, 1500.0)
#: First lateral critical speed the paper considers (vertical, high amplification), rpm.
CRITICAL_RPM = 1090.0
#: First three torsional natural frequencies, Hz.
TORSIONAL_HZ: tuple[float, ...] = (132.48, 545.64, 1180.63)
#: Damped natural frequencies of the housing (obstacle) out of contact, Hz.
HOUSING_HZ: tuple[float, ...] = (25.41, 43.01, 51.41, 70.73, 70.73, 74.22)
#: RMS of the housing's horizontal displacement with rub, µm.
HOUSING_RMS_UM: dict[float, float] = {700.0: 0.1415, 1090.0: 1.6087, 1500.0: 0.7083}
#: RMS of the torsional vibration at the rubbing node with rub, µrad.
TORSIONAL_RMS_URAD: dict[float, float] = {700.0: 1.7270, 1090.0: 1.7763, 1500.0: 2.4921}
#: Contacts per rubbing arc the paper reports (700 rpm: "randomly between 2 and 4 times";
#: 1090 rpm: continuous, one per revolution).
CONTACTS_PER_ARC: dict[float, tuple[float, float]] = {700.0: (2.0, 4.0), 1090.0: (1.0, 1.0)}
#: Time after which the paper's 1090 rpm run is quasi-steady ("only after about 3 seconds"), s.
SETTLING_S: dict[float, float] = {1090.0: 3.0}
#: Ratio of contact force to static bearing load quoted by the paper.
FORCE_TO_LOAD = 0.05
#: Time step and duration of the paper's runs, s.
DT_S = 1e-4
DURATION_S = 10.0
