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

from ...problems.zermelo import Zermelo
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


def geometry(problem) -> PlaneGeometry:
    """The geometry of `problem`'s frame."""
    return PlaneGeometry(problem)
