"""Steady or time-varying wind (current) fields in the plane (MODELS.md §4).

A wind field gives the velocity (u, v) of the air at (x, y, t) and its spatial gradient
(u_x, u_y, v_x, v_y), which the Zermelo steering equation needs:

    β̇ = v_x sin²β + (u_x − v_y) sin β cos β − u_y cos²β      (seed 000 eq. 21)

The analytic fields accept NumPy arrays (broadcast together) and CasADi symbols.

This module is also the public namespace `flightopt.wind`: `Uniform`, `LinearShear`,
`RankineVortex` here, and `Expression` (a wind from formulas) and `Grid` (a wind sampled
on a grid, as read from NetCDF) loaded on first use, since they need CasADi or SciPy's
splines; and the winds on the sphere (`wind_sphere`: u east, v north of latitude and
longitude): `SolidBodyRotation`, `LatLonExpression`, and `Forecast` (a GRIB or NetCDF
forecast on a latitude–longitude grid).

An extremal's right-hand side needs both at every point, and shooting evaluates it some
10⁴ times a solve: `velocity_and_gradient` gives all six numbers in one call, sharing
the work the two would repeat (the fields here offer it; `fused_evaluation` composes it
for a field that does not).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Protocol, runtime_checkable

from . import _backend as B

if TYPE_CHECKING:  # loaded on first use by __getattr__ below
    from .wind_expression import Expression
    from .wind_forecast import Forecast
    from .wind_grid import Grid
    from .wind_sphere import SolidBodyRotation
    from .wind_sphere_expression import LatLonExpression


@runtime_checkable
class WindField(Protocol):
    """What every wind field offers. `time_dependent` tells solvers whether t matters."""

    @property
    def time_dependent(self) -> bool:
        """Whether the field changes with t (read only: a frozen field qualifies)."""

    def velocity(self, x, y, t=0.0):
        """(u, v), m/s."""

    def gradient(self, x, y, t=0.0):
        """(∂u/∂x, ∂u/∂y, ∂v/∂x, ∂v/∂y), 1/s."""


def fused_evaluation(field: WindField):
    """A function (x, y, t) → (u, v, u_x, u_y, v_x, v_y): the field's own
    `velocity_and_gradient` where it has one, else its velocity and then its gradient."""
    fused = getattr(field, "velocity_and_gradient", None)
    if fused is not None:
        return fused

    def both(x, y, t=0.0):
        return (*field.velocity(x, y, t), *field.gradient(x, y, t))

    return both


def _zero(x):
    return 0 * x


@dataclass(frozen=True)
class Uniform:
    """Constant wind (u, v)."""

    u: float = 0.0
    v: float = 0.0
    time_dependent = False

    def velocity(self, x, y, t=0.0):
        return self.u + _zero(x + y), self.v + _zero(x + y)

    def gradient(self, x, y, t=0.0):
        z = _zero(x + y)
        return z, z, z, z

    def velocity_and_gradient(self, x, y, t=0.0):
        """(u, v, u_x, u_y, v_x, v_y) in one call."""
        z = _zero(x + y)
        return self.u + z, self.v + z, z, z, z, z


@dataclass(frozen=True)
class LinearShear:
    """The seed's field: u = −rate·y, v = 0 (rate = V/h in seed 000)."""

    rate: float
    time_dependent = False

    def velocity(self, x, y, t=0.0):
        return -self.rate * y + _zero(x), _zero(x + y)

    def gradient(self, x, y, t=0.0):
        z = _zero(x + y)
        return z, -self.rate + z, z, z

    def velocity_and_gradient(self, x, y, t=0.0):
        """(u, v, u_x, u_y, v_x, v_y) in one call."""
        z = _zero(x + y)
        return -self.rate * y + z, z, z, -self.rate + z, z, z


@dataclass(frozen=True)
class RankineVortex:
    """A Rankine vortex centred at (x0, y0): solid-body rotation inside the core radius a,
    potential vortex outside; tangential speed Γ r/(2π a²) for r ≤ a, Γ/(2π r) beyond
    (Γ = circulation, m²/s, positive counter-clockwise).

    Its velocity is continuous, its gradient jumps at r = a (paths that cross the core
    edge have a kink in their heading rate, which shooting tolerates).
    """

    x0: float
    y0: float
    circulation: float
    core_radius: float
    time_dependent = False

    def _factor(self, dx, dy):
        """ω(r) such that (u, v) = ω·(−dy, dx), and r² = dx² + dy²."""
        r2 = dx * dx + dy * dy
        a2 = self.core_radius**2
        k = self.circulation / (2 * math.pi)
        return _select(r2 <= a2, k / a2 + _zero(r2), k / B.fmax(r2, a2)), r2

    def velocity(self, x, y, t=0.0):
        dx, dy = x - self.x0, y - self.y0
        w, _ = self._factor(dx, dy)
        return -w * dy, w * dx

    def gradient(self, x, y, t=0.0):
        dx, dy = x - self.x0, y - self.y0
        w, r2 = self._factor(dx, dy)
        # Outside: ω = k/r², ∂ω/∂x = −2k dx/r⁴ = −2ω dx/r²; inside ω is constant.
        a2 = self.core_radius**2
        outside = _select(r2 <= a2, _zero(r2), 1 + _zero(r2))
        wx = -2 * w * dx / B.fmax(r2, a2) * outside
        wy = -2 * w * dy / B.fmax(r2, a2) * outside
        return -wx * dy, -wy * dy - w, wx * dx + w, wy * dx

    def velocity_and_gradient(self, x, y, t=0.0):
        """(u, v, u_x, u_y, v_x, v_y) in one call; on floats by plain arithmetic (the
        array path's `np.where` would turn every number into a 0-d array)."""
        if not (isinstance(x, float | int) and isinstance(y, float | int)):
            return (*self.velocity(x, y, t), *self.gradient(x, y, t))
        dx, dy = x - self.x0, y - self.y0
        r2 = dx * dx + dy * dy
        a2 = self.core_radius**2
        k = self.circulation / (2 * math.pi)
        if r2 <= a2:  # solid-body rotation: ω = k/a² is constant
            w = k / a2
            return -w * dy, w * dx, 0.0, -w, w, 0.0
        w = k / r2  # NaN lands here, and stays NaN, as on arrays
        wx, wy = -2 * w * dx / r2, -2 * w * dy / r2
        return -w * dy, w * dx, -wx * dy, -wy * dy - w, wx * dx + w, wy * dx


def _select(condition, a, b):
    if B._is_casadi(a, b):
        import casadi

        return casadi.if_else(condition, a, b)
    import numpy as np

    return np.where(condition, a, b)


_LAZY = {
    "Expression": ".wind_expression",
    "Grid": ".wind_grid",
    "SolidBodyRotation": ".wind_sphere",
    "LatLonExpression": ".wind_sphere_expression",
    "Forecast": ".wind_forecast",
}


def __getattr__(name: str):
    """The fields of other modules (formulas, grids, the sphere's winds), imported when
    first asked for (PEP 562)."""
    if name in _LAZY:
        import importlib

        return getattr(importlib.import_module(_LAZY[name], __package__), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


__all__ = [
    "Expression",
    "Forecast",
    "Grid",
    "LatLonExpression",
    "LinearShear",
    "RankineVortex",
    "SolidBodyRotation",
    "Uniform",
    "WindField",
]
