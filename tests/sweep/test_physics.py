"""Regime boundaries of a sweep against independent physics.

Onset of contact: without contact the rotor runs on its linear unbalance orbit
x(t) = Re(X e^{iΩt}) about its static position (rubsim.analysis.unbalance, solved in the
frequency domain, independent of the time integration); the seal's point contact in +x is
touched once max x = |X| reaches the clearance. So in a clearance sweep the no-contact
boundary sits at |X| of the seal node at each speed.
"""

import logging
import warnings

import numpy as np
import pytest

from rubsim.analysis.unbalance import unbalance_response
from rubsim.config.loader import load_rig
from rubsim.sweep import sweep

RPM = np.pi / 30


@pytest.fixture(scope="module")
def client():
    distributed = pytest.importorskip("distributed")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        c = distributed.Client(processes=False, n_workers=1, threads_per_worker=2,
                               dashboard_address=None, silence_logs=logging.ERROR)
    yield c
    c.close()


def test_no_contact_boundary_is_the_linear_unbalance_orbit_at_the_seal(client):
    rig = load_rig("two_disk")  # point contact at the seal, direction +x
    speeds = np.array([2000.0, 3000.0])
    amp = np.abs(unbalance_response(rig, speeds * RPM).complex_amplitude("seal", "x"))
    margin = 0.03
    clearances = sorted(float(a * f) for a in amp for f in (1 - margin, 1 + margin))
    ds = sweep("two_disk", {"speed": list(speeds), "contact.clearance": clearances},
               duration=0.2, settle=0.05, client=client, revolutions=16)
    assert (ds["status"] == 1).all()
    for s, a in zip(speeds, amp):
        for c in clearances:
            regime = ds["contact_regime"].sel(speed=s, **{"contact.clearance": c}).item()
            touches = regime != "no_contact"
            assert touches == (c < a), (s, c * 1e6, a * 1e6, regime)
    # and the non-rubbing points' 1X amplitude is that orbit (order fit vs frequency domain)
    for s, a in zip(speeds, amp):
        c = max(clearances)
        one_x = ds["order_amplitude"].sel(speed=s, axis="x", order=1.0,
                                          **{"contact.clearance": c}).item()
        assert one_x == pytest.approx(a * 1e6, rel=2e-3)
