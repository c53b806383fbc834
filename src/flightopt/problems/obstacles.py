"""No-fly zones of a Zermelo route: circles and polygons on the plane or the sphere.

A route must stay out of every zone (its boundary may be touched). On the plane a
circle is the disc |r − centre| < radius and a polygon its interior; on the sphere the
circle is the cap within `radius` (m, along the surface) of its centre and a polygon's
edges are great-circle arcs between its corners.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from ..errors import InvalidInputError
from . import _validate as check
from ._fields import check_fields, quantity
from .zermelo import Point
from .zermelo_sphere import LatLon

Place = Point | LatLon


@dataclass(frozen=True)
class Circle:
    """A round zone: `centre` (a `Point` on the plane, a `LatLon` on the sphere) and
    `radius`, m (> 0; along the surface on the sphere).

    Examples
    --------
    >>> import flightopt
    >>> flightopt.Circle(flightopt.Point(5.0, 0.0), radius=1.0)
    Circle(centre=Point(x=5.0, y=0.0), radius=1.0)
    """

    centre: Place
    radius: float = field(metadata=quantity("m", "a length", check.positive))

    def validate(self, prefix: str) -> None:
        check_fields(self, prefix)
        if not isinstance(self.centre, Point | LatLon):
            raise InvalidInputError(f"{prefix}.centre", "must be a Point or a LatLon")
        self.centre.validate(prefix)


@dataclass(frozen=True)
class Polygon:
    """A zone bounded by straight edges (great-circle arcs on the sphere) between its
    `points`, in order (at least 3 distinct corners; the last joins the first).

    Examples
    --------
    >>> import flightopt
    >>> P = flightopt.Point
    >>> len(flightopt.Polygon((P(0, 0), P(1, 0), P(0, 1))).points)
    3
    """

    points: tuple[Place, ...]

    def validate(self, prefix: str) -> None:
        points = tuple(self.points)
        if len(points) < 3:
            raise InvalidInputError(f"{prefix}.points", "needs at least 3 corners", len(points))
        kinds = {type(p) for p in points}
        if not kinds <= {Point, LatLon} or len(kinds) != 1:
            raise InvalidInputError(
                f"{prefix}.points", "must all be Points (plane) or all LatLons (sphere)"
            )
        for i, p in enumerate(points):
            p.validate(f"{prefix}.points[{i}]")
        if len(set(points)) < 3:
            raise InvalidInputError(f"{prefix}.points", "needs at least 3 distinct corners")


Obstacle = Circle | Polygon


def validate_obstacles(obstacles: tuple, sphere: bool) -> tuple:
    """`obstacles` as a tuple, each checked and of the frame's kind of place."""
    if not isinstance(obstacles, tuple | list):
        raise InvalidInputError("obstacles", "must be a list of Circle and Polygon zones")
    place = LatLon if sphere else Point
    frame = "the sphere (LatLon)" if sphere else "the plane (Point)"
    for i, zone in enumerate(obstacles):
        prefix = f"obstacles[{i}]"
        if not isinstance(zone, Circle | Polygon):
            raise InvalidInputError(prefix, "must be a Circle or a Polygon", type(zone).__name__)
        zone.validate(prefix)
        places = [zone.centre] if isinstance(zone, Circle) else list(zone.points)
        if not all(isinstance(p, place) for p in places):
            raise InvalidInputError(prefix, f"must be placed on {frame}, as the route is")
    return tuple(obstacles)
