"""Imported by each local worker as it starts (``distributed`` preload): the modules a point
needs, so the first point does not pay for them. Importing compiles nothing: the numba
kernels are loaded from the on-disk cache at their first call."""

import rubsim.config.loader  # noqa: F401
import rubsim.signal.contact_stats  # noqa: F401
import rubsim.signal.full_spectrum  # noqa: F401
import rubsim.signal.orders  # noqa: F401
import rubsim.simulation.run  # noqa: F401
import rubsim.sweep.point  # noqa: F401
