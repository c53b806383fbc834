"""Winds on the sphere: eastward u and northward v as functions of latitude, longitude and
time (MODELS.md §4, Zermelo navigation on the Earth).

A sphere wind gives, at latitude φ and longitude λ (radians) and time t (s since the
flight's start),

- ``velocity(lat, lon, t)`` → (u, v), m/s: u towards the east, v towards the north;
- ``gradient(lat, lon, t)`` → (∂u/∂φ, ∂u/∂λ, ∂v/∂φ, ∂v/∂λ), m/s per radian;
- ``velocity_and_gradient(lat, lon, t)`` → all six in one call;

and ``time_dependent``, and the class attribute ``on_sphere = True``, which tells it
from a planar field with the same methods (`is_sphere_wind`). A field known only on
part of the sphere or for part of the time (a forecast) also has ``contains(lat, lon)``
and ``time_range`` (t_first, t_last), and holds its edge values beyond them, so that an
integrator may step past an edge; the solvers
and the verification refuse a route that leaves the field (`flightopt.solvers.shooting
.zermelo_sphere`).

The steering law on the sphere needs the gradient per radian; the metric factors
(1/R, 1/(R cos φ)) and the curvature terms are the flight's business
(`solvers.shooting.zermelo_geometry`, `verification.zermelo_sphere`), not the field's.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import ClassVar, Protocol, runtime_checkable

from . import _backend as B


@runtime_checkable
class SphereWind(Protocol):
    """What every wind on the sphere offers (angles in radians, speeds in m/s)."""

    @property
    def time_dependent(self) -> bool:
        """Whether the field changes with t."""

    def velocity(self, lat, lon, t=0.0):
        """(u, v), m/s: eastward, northward."""

    def gradient(self, lat, lon, t=0.0):
        """(∂u/∂φ, ∂u/∂λ, ∂v/∂φ, ∂v/∂λ), m/s per radian."""


def is_sphere_wind(field: object) -> bool:
    """Whether `field` is a wind on the sphere (a planar `WindField` has the same method
    names, with x, y in m instead of latitude and longitude)."""
    return isinstance(field, SphereWind) and getattr(field, "on_sphere", False) is True


@dataclass(frozen=True)
class SolidBodyRotation:
    """u = U cos φ, v = 0: the air turns with the sphere about its axis at Ω = U/R.

    The zonal flow of the standard shallow-water test cases (Williamson et al., *J.
    Comput. Phys.* 102, 1992, test case 1 with α = 0). Seen from the frame that turns
    with the air, the air is still, so the fastest route is a great circle there: the
    exact answer the tests compare with.

    Parameters
    ----------
    equatorial_speed : float
        U, m/s: the eastward wind at the equator (negative: westward).
    """

    equatorial_speed: float
    time_dependent: bool = field(default=False, init=False, repr=False)
    on_sphere: ClassVar[bool] = True

    def velocity(self, lat, lon, t=0.0):
        return self.equatorial_speed * B.cos(lat), 0.0 * lat

    def gradient(self, lat, lon, t=0.0):
        zero = 0.0 * lat
        return -self.equatorial_speed * B.sin(lat), zero, zero, zero

    def velocity_and_gradient(self, lat, lon, t=0.0):
        U = self.equatorial_speed
        if type(lat) is float:
            c, s = math.cos(lat), math.sin(lat)
            return U * c, 0.0, -U * s, 0.0, 0.0, 0.0
        return (*self.velocity(lat, lon, t), *self.gradient(lat, lon, t))
