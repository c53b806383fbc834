"""Where a Zermelo fan flies: the state of an extremal and what "hitting the target" is.

The fan (`zermelo.py`) samples extremals by one angle, their initial heading, and
brackets the ones through the target by the sign of their miss. Everything that depends
on the frame — the state and its right-hand side, the event of a closest approach, the
signed miss, the heading in the output's convention, the path's named coordinates — sits
behind this interface, so the plane and the sphere share one fan:

- ``distance``: the start–target length scale (m), which tolerances are relative to;
- ``still_time``: ``distance / airspeed`` (s), which the horizon is a multiple of;
- ``rhs(t, *state)``: the extremal's right-hand side on floats (for `dop853.integrate`);
- ``initial(angle)``: the state at t = 0 of the extremal setting out at `angle` (rad);
- ``events``: the closest-approach event first (terminal count left to the fan, rising
  zeros only), then any domain events (leaving a gridded wind);
- ``miss(t, state)``: (signed miss, distance) at a closest approach, or None where the
  vehicle stands still (the wind cancels the airspeed);
- ``trajectory(t, states)``: (states, controls) dicts of named arrays for the result;
- ``heading_deg(state)``: the heading of the output's convention, degrees in [0, 360).
"""

from __future__ import annotations

import dataclasses
import math
from typing import cast

import numpy as np

from ...problems.zermelo import Zermelo
from ...problems.zermelo_sphere import ZermeloSphere
from . import zermelo_sphere_flight as sphere
from ._events import mark_event
from .zermelo_flight import ClampedWind, domain_event, extremal_rhs


class PlaneGeometry:
    """The plane: state (x, y, β), β the heading from +x towards +y; the fan angle is β."""

    def __init__(self, problem: Zermelo) -> None:
        self._gridded = getattr(problem.wind, "bounds", None) is not None
        if self._gridded:
            problem = dataclasses.replace(problem, wind=ClampedWind(problem.wind))
        self.problem = problem
        self.distance = problem.distance
        self.still_time = self.distance / problem.airspeed
        self.rhs = extremal_rhs(problem)
        xt, yt = problem.target.x, problem.target.y
        self._target = (xt, yt)

        def closest(t, s, ds):  # (r − r_T)·ṙ: rising through 0 at a closest approach
            return (s[0] - xt) * ds[0] + (s[1] - yt) * ds[1]

        domain = domain_event(problem)
        self.events = [mark_event(closest, terminal=False, direction=1)] + (
            [domain] if domain else []
        )

    def outside(self) -> str | None:
        """Why the start or the target cannot be flown from or to (outside a wind
        grid), or None."""
        if not self._gridded:
            return None
        p, grid = self.problem, cast(ClampedWind, self.problem.wind).wind
        if grid.contains(p.start.x, p.start.y) and grid.contains(p.target.x, p.target.y):
            return None
        bounds = grid.bounds[:2]
        return f"the start or the target lies outside the wind grid {bounds}: extend the grid"

    def initial(self, angle: float) -> tuple[float, ...]:
        return (self.problem.start.x, self.problem.start.y, angle)

    def miss(self, t: float, state) -> tuple[float, float] | None:
        """(ṙ × (r − r_T))/|ṙ| and |r − r_T|."""
        dx, dy, _ = self.rhs(t, *state)
        ex, ey = state[0] - self._target[0], state[1] - self._target[1]
        speed = math.hypot(dx, dy)
        if speed == 0:
            return None
        return (dx * ey - dy * ex) / speed, math.hypot(ex, ey)

    def trajectory(self, t, states) -> tuple[dict, dict]:
        x, y, heading = states
        return {"x": x, "y": y}, {"heading": heading}

    def heading_deg(self, state) -> float:
        return math.degrees(float(state[2])) % 360.0

    def heading_law(self, solution):
        """The control law the verification flies: β(t), rad."""
        return lambda t: solution.sol(t)[2]


class SphereGeometry:
    """The sphere: state (s, d), the unit position and the unit heading (six floats,
    `zermelo_sphere_flight`); the fan angle is the initial heading ψ0 from north,
    clockwise. Distances are along great circles, in m."""

    def __init__(self, problem: ZermeloSphere) -> None:
        self.problem = problem
        self.radius = R = problem.radius
        self.distance = problem.distance
        self.still_time = self.distance / problem.airspeed
        self.rhs = sphere.extremal_rhs(problem)
        self._start = problem.start.unit_vector()
        tx, ty, tz = self._target = problem.target.unit_vector()

        def closest(t, s, ds):  # −ṡ·s_T: rising through 0 where s·s_T stops growing
            return -R * (ds[0] * tx + ds[1] * ty + ds[2] * tz)

        self.events = [mark_event(closest, terminal=False, direction=1)]
        time_range = getattr(problem.wind, "time_range", None)
        if time_range is not None:
            last = float(time_range[1])

            def forecast_ends(t, s, ds):  # the flight may not outlast the wind it knows
                return last - t

            self.events.append(mark_event(forecast_ends, terminal=True, direction=-1))

    def outside(self) -> str | None:
        contains = getattr(self.problem.wind, "contains", None)
        if contains is None:
            return None
        p = self.problem
        for name, place in (("start", p.start), ("target", p.target)):
            if not contains(math.radians(place.lat), math.radians(place.lon)):
                return (
                    f"the {name} ({place.lat:g}°, {place.lon:g}°) lies outside the wind "
                    "forecast's area: use a forecast that covers the route"
                )
        return None

    def initial(self, angle: float) -> tuple[float, ...]:
        sx, sy, sz = self._start
        (ex, ey, ez), (nx, ny, nz) = _basis(sx, sy, sz)
        a, b = math.sin(angle), math.cos(angle)
        return (sx, sy, sz, a * ex + b * nx, a * ey + b * ny, a * ez + b * nz)

    def miss(self, t: float, state) -> tuple[float, float] | None:
        """R (ṡ × (s − s_T))·s / |ṡ| (signed by the side the target lies on) and the
        great-circle distance R·∠(s, s_T)."""
        sx, sy, sz = state[0], state[1], state[2]
        vx, vy, vz = self.rhs(t, *state)[:3]
        speed = math.sqrt(vx * vx + vy * vy + vz * vz)
        if speed == 0:
            return None
        tx, ty, tz = self._target
        ax, ay, az = sx - tx, sy - ty, sz - tz
        cx, cy, cz = vy * az - vz * ay, vz * ax - vx * az, vx * ay - vy * ax
        signed = self.radius * (cx * sx + cy * sy + cz * sz) / speed
        kx, ky, kz = sy * tz - sz * ty, sz * tx - sx * tz, sx * ty - sy * tx
        angle = math.atan2(math.sqrt(kx * kx + ky * ky + kz * kz), sx * tx + sy * ty + sz * tz)
        return signed, self.radius * angle

    def trajectory(self, t, states) -> tuple[dict, dict]:
        sx, sy, sz = states[0], states[1], states[2]
        lat = np.degrees(np.arctan2(sz, np.hypot(sx, sy)))
        lon = np.degrees(np.arctan2(sy, sx))
        return {"lat": lat, "lon": lon}, {"heading": sphere.heading(*states)}

    def heading_deg(self, state) -> float:
        return math.degrees(float(sphere.heading(*state))) % 360.0

    def heading_law(self, solution):
        """The control law the verification flies: ψ(t) from north, clockwise, rad."""
        return lambda t: sphere.heading(*solution.sol(t))


def _basis(sx: float, sy: float, sz: float):
    """East and north at s; at a pole, east along +y (north = s × east)."""
    c = math.hypot(sx, sy)
    if c == 0:
        return (0.0, 1.0, 0.0), (-sz, 0.0, 0.0)
    return (-sy / c, sx / c, 0.0), (-sz * sx / c, -sz * sy / c, c)


def geometry(problem) -> PlaneGeometry | SphereGeometry:
    """The geometry of `problem`'s frame."""
    if isinstance(problem, ZermeloSphere):
        return SphereGeometry(problem)
    return PlaneGeometry(problem)
