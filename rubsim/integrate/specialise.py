"""A copy of the compiled step loop that calls a user force.

The cached step loop (:func:`._step_loop.newmark_run`) calls
:data:`._contact_kernel.user_force_hook`, which is a no-op. numba cannot cache a kernel that
takes a function as an argument (it is recompiled in every process), so rather than slowing
every run, a run with a :class:`~rubsim.integrate.specs.UserForce` gets its own copies of
the three functions on the way to the hook (``nonlinear_eval``, ``newton_contact``,
``newmark_run``), with the hook name bound to the user's compiled function. The copies are
compiled once per process and user function (a few seconds; not cached on disk: the user's
function may change between runs), then kept for the life of the process.
"""

from __future__ import annotations

import types
from collections.abc import Callable

from numba import njit

from . import _contact_kernel, _newton, _step_loop
from .bundles import FASTMATH

_CACHE: dict[Callable, tuple[Callable, Callable]] = {}


def _copy(dispatcher, overrides: dict, **flags):
    """A new (uncached) njit function with ``dispatcher``'s code and some globals replaced."""
    py = getattr(dispatcher, "py_func", dispatcher)  # (a plain function with the JIT off)
    glb = dict(py.__globals__)
    glb.update(overrides)
    func = types.FunctionType(py.__code__, glb, py.__name__, py.__defaults__, py.__closure__)
    func.__qualname__ = py.__qualname__ + "_user"
    func.__doc__ = py.__doc__
    return njit(cache=False, **flags)(func)


def step_loop_with(user_function: Callable) -> tuple[Callable, Callable]:
    """``(newmark_run, nonlinear_eval)`` calling ``user_function`` as the user force.

    Parameters
    ----------
    user_function : numba dispatcher
        ``f(t, x, v, speed, force, dfdx, dfdv)`` (:class:`~rubsim.integrate.specs.UserForce`).
    """
    if user_function in _CACHE:
        return _CACHE[user_function]
    nl_eval = _copy(_contact_kernel.nonlinear_eval, {"user_force_hook": user_function})
    newton = _copy(_newton.newton_contact, {"nonlinear_eval": nl_eval})
    run = _copy(
        _step_loop.newmark_run,
        {"nonlinear_eval": nl_eval, "newton_contact": newton},
        fastmath=FASTMATH,
    )
    _CACHE[user_function] = (run, nl_eval)
    return run, nl_eval
