"""Elementary functions that work on NumPy arrays and on CasADi symbols alike.

The physics in `flightopt.models` is written once and evaluated by the closed forms and
the re-simulation (NumPy) and, later, by collocation (CasADi SX/MX). CasADi is imported
only when a CasADi object is actually passed in.
"""

from __future__ import annotations

import math

import numpy as np

_PLAIN = (float, int)
"""Python and NumPy scalars (np.float64 is a float): the hot path inside ODE right-hand
sides, where `math` is several times faster than NumPy's ufuncs."""


def _scalar(fast, ufunc, x):
    try:
        return fast(x)
    except (OverflowError, ValueError):  # keep NumPy's inf/nan semantics
        with np.errstate(all="ignore"):
            return float(ufunc(x))


def _is_casadi(*xs: object) -> bool:
    return any(type(x).__module__.startswith("casadi") for x in xs)


def _casadi():
    import casadi

    return casadi


def exp(x):
    if isinstance(x, _PLAIN):
        return _scalar(math.exp, np.exp, x)
    return _casadi().exp(x) if _is_casadi(x) else np.exp(x)


def sqrt(x):
    if isinstance(x, _PLAIN):
        return _scalar(math.sqrt, np.sqrt, x)
    return _casadi().sqrt(x) if _is_casadi(x) else np.sqrt(x)


def sin(x):
    if isinstance(x, _PLAIN):
        return _scalar(math.sin, np.sin, x)
    return _casadi().sin(x) if _is_casadi(x) else np.sin(x)


def cos(x):
    if isinstance(x, _PLAIN):
        return _scalar(math.cos, np.cos, x)
    return _casadi().cos(x) if _is_casadi(x) else np.cos(x)


def fabs(x):
    return _casadi().fabs(x) if _is_casadi(x) else np.abs(x)


def hypot(*xs):
    """Euclidean norm of the components `xs`."""
    total = 0
    for x in xs:
        total = total + x * x
    return sqrt(total)


def fmax(a, b):
    return _casadi().fmax(a, b) if _is_casadi(a, b) else np.maximum(a, b)
