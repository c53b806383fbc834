"""Zermelo navigation on the sphere: the fastest route between two places on the Earth
through a wind field (MODELS.md §4, on the sphere; issue "Zermelo navigation on the
Earth").

A vehicle with constant airspeed V steers its heading ψ (from north, clockwise); the
wind blows u towards the east and v towards the north. On a sphere of radius R, at
latitude φ and longitude λ,

    φ̇ = (V cos ψ + v)/R,        λ̇ = (V sin ψ + u)/(R cos φ),

and the time-optimal heading obeys the steering law on the sphere (the Hamiltonian's
costates eliminated, as in the plane, seed 000 eq. 21; Bijlsma, *J. Navigation* 54(2),
2001, for ships on the Earth):

    ψ̇ = [sin ψ cos ψ v_φ + sin²ψ u_φ − (cos²ψ v_λ + sin ψ cos ψ u_λ)/cos φ]/R
         + tan φ (V sin ψ + u sin²ψ + v sin ψ cos ψ)/R,

with subscripts the partial derivatives per radian. The last term is the curvature of
the sphere: in still air it is ψ̇ = V sin ψ tan φ / R, Clairaut's law cos φ sin ψ =
const of a great circle. The solvers fly these equations in their singularity-free
Cartesian form (`solvers.shooting.zermelo_geometry`), so that a route may pass the
pole.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import ClassVar

from ..errors import InvalidInputError
from ..models.wind_sphere import SphereWind, is_sphere_wind
from . import _validate as check
from ._fields import check_fields, quantity

EARTH_RADIUS = 6_371_000.0
"""The mean radius of the Earth, m (IUGG)."""


def _latitude(key: str, value: object) -> float:
    lat = check.number(key, value)
    if not -90.0 <= lat <= 90.0:
        raise InvalidInputError(key, "must lie between -90 and 90 degrees", lat)
    return lat


def _longitude(key: str, value: object) -> float:
    lon = check.number(key, value)
    if not -360.0 <= lon <= 360.0:
        raise InvalidInputError(key, "must lie between -360 and 360 degrees", lon)
    return lon


@dataclass(frozen=True)
class LatLon:
    """A place on the sphere: latitude and longitude in degrees.

    Examples
    --------
    >>> import flightopt
    >>> flightopt.LatLon(50.1, 14.4)
    LatLon(lat=50.1, lon=14.4)
    """

    lat: float = field(metadata=quantity("deg", "an angle", _latitude))
    lon: float = field(metadata=quantity("deg", "an angle", _longitude))

    def validate(self, prefix: str) -> None:
        check_fields(self, prefix)

    def unit_vector(self) -> tuple[float, float, float]:
        """The point on the unit sphere (x towards 0°N 0°E, z towards the north pole)."""
        phi, lam = math.radians(self.lat), math.radians(self.lon)
        return (math.cos(phi) * math.cos(lam), math.cos(phi) * math.sin(lam), math.sin(phi))


def central_angle(a: LatLon, b: LatLon) -> float:
    """The angle between two places seen from the centre, rad (atan2 form: accurate for
    neighbouring and for antipodal points alike)."""
    (ax, ay, az), (bx, by, bz) = a.unit_vector(), b.unit_vector()
    cx, cy, cz = ay * bz - az * by, az * bx - ax * bz, ax * by - ay * bx
    return math.atan2(math.sqrt(cx * cx + cy * cy + cz * cz), ax * bx + ay * by + az * bz)


@dataclass(frozen=True)
class ZermeloSphere:
    """Steer from `start` to `target` on a sphere in the least time through `wind`.

    Methods that apply: ``shooting`` (the fan of extremals of the steering law on the
    sphere).

    Parameters
    ----------
    airspeed : float
        V, m/s (> 0): the constant speed through the moving air.
    wind : SphereWind
        u (east) and v (north), m/s, as functions of latitude, longitude and time: a
        field of `flightopt.wind` (``SolidBodyRotation``, ``LatLonExpression``, or a
        ``Forecast`` read from a GRIB or NetCDF file).
    start, target : LatLon
        Where the vehicle starts and where it must arrive, degrees.
    radius : float
        R, m (> 0): the sphere's radius; default the Earth's mean radius, 6371 km.
    obstacles : tuple of Circle or Polygon
        No-fly zones (`flightopt.Circle`, `flightopt.Polygon` placed by `LatLon`) the
        route must stay out of; default none.

    References
    ----------
    Zermelo, *ZAMM* 11, 1931; Bijlsma, *J. Navigation* 54(2), 2001 (the steering law on
    the sphere).

    Examples
    --------
    In still air the fastest route is the great circle:

    >>> import flightopt
    >>> problem = flightopt.ZermeloSphere(
    ...     airspeed=100.0,
    ...     wind=flightopt.wind.SolidBodyRotation(0.0),
    ...     start=flightopt.LatLon(50.0, 14.0),
    ...     target=flightopt.LatLon(40.7, -74.0),
    ... )
    >>> result = flightopt.solve(problem)
    >>> round(result["final_time"] / problem.great_circle_time, 10)
    1.0
    """

    airspeed: float = field(
        metadata=quantity("m/s", "a speed", check.positive, key="vehicle.airspeed")
    )
    wind: SphereWind
    start: LatLon
    target: LatLon
    radius: float = field(
        default=EARTH_RADIUS,
        metadata=quantity("m", "a length", check.positive, key="frame.radius"),
    )
    obstacles: tuple = ()

    kind: ClassVar[str] = "zermelo-sphere"
    QUANTITIES: ClassVar[dict[str, str]] = {
        "final_time": "s",
        "initial_heading_deg": "deg",
        "final_heading_deg": "deg",
    }

    def __post_init__(self) -> None:
        check_fields(self)
        if not is_sphere_wind(self.wind):
            raise InvalidInputError(
                "wind",
                "must be a wind on the sphere (u east, v north as functions of latitude "
                "and longitude), not a planar field",
                type(self.wind).__name__,
            )
        self.start.validate("start")
        self.target.validate("target")
        from .obstacles import validate_obstacles  # obstacles places zones by Point/LatLon

        object.__setattr__(self, "obstacles", validate_obstacles(self.obstacles, True))

    @property
    def distance(self) -> float:
        """The great-circle distance from start to target, m."""
        return self.radius * central_angle(self.start, self.target)

    @property
    def great_circle_time(self) -> float:
        """The time in still air, distance / airspeed, s."""
        return self.distance / self.airspeed
