"""Flying the extremals of a Zermelo fan and following one closest approach across headings.

An extremal is fixed by its initial heading (the fan angle). `Fan` flies it through the
frame's geometry (`zermelo_geometry`: only its documented members are used, so the plane
and the sphere share this code) up to a time window, and lists every closest approach
to the target before the window's end: (signed miss, time, distance). There is no limit
on their number, and they are not told apart by their number (which jumps where an
extremal gains or loses a loop between neighbouring headings) but by continuity: the
approach of a heading that continues one of a neighbour's is the one nearest to it in
time (`nearest`), and a root in the heading follows that approach (`Fan.root`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from scipy.optimize import brentq

from ...errors import FlightoptError
from ._events import mark_event
from .dop853 import integrate
from .zermelo_geometry import geometry


@dataclass(frozen=True)
class Approach:
    """One closest approach of an extremal to the target."""

    miss: float
    """Signed miss (m): its sign tells on which side of the target the path passes."""
    t: float
    distance: float


def nearest(approaches: list[Approach], t: float, within: float = math.inf) -> Approach | None:
    """The approach closest in time to `t`, if it is within `within` of it."""
    best = min(approaches, key=lambda a: abs(a.t - t), default=None)
    return best if best is not None and abs(best.t - t) <= within else None


class Fan:
    """Extremals from the start, flown at one tolerance to (at most) a time window.

    Flights are kept per heading (the last one flown there; one flown further serves a
    shorter request), with their approaches; `nfev` counts every right-hand side
    evaluation, those of dense outputs built later included.
    """

    def __init__(self, problem, window: float, rtol: float, dense: bool = False) -> None:
        self.geometry = geometry(problem)
        self.window, self.rtol, self.dense = window, rtol, dense
        self._flights: list = []
        self._seen: dict[float, tuple[float, list[Approach], object]] = {}
        closest, *domain = self.geometry.events
        approach = mark_event(lambda t, s, ds: closest(t, s, ds), terminal=False, direction=1)
        self.events = [approach, *domain]

    @property
    def nfev(self) -> int:
        return sum(flight.nfev for flight in self._flights)

    @property
    def flights(self) -> int:
        return len(self._flights)

    def approaches(self, heading: float, until: float | None = None) -> list[Approach]:
        """The closest approaches of the extremal setting out at `heading` (rad), flown
        to `until` (default: the window), in time order; [] if it cannot be flown."""
        end = self.window if until is None else min(until, self.window)
        seen = self._seen.get(heading)
        if seen is not None and seen[0] >= end:
            return seen[1]
        try:
            sol = integrate(
                self.geometry.rhs,
                (0.0, end),
                self.geometry.initial(heading),
                rtol=self.rtol,
                atol=self.rtol,
                events=self.events,
                dense_output=self.dense,
            )
        except FlightoptError:  # left the domain of the wind field
            self._seen[heading] = (math.inf, [], None)
            return []
        self._flights.append(sol)
        out = []
        for t, s in zip(sol.t_events[0], sol.y_events[0], strict=True):
            miss = self.geometry.miss(t, s)
            if miss is not None:  # None: a standstill, not an approach
                out.append(Approach(miss[0], float(t), miss[1]))
        self._seen[heading] = (end if sol.success else math.inf, out, sol)
        return out

    def flight(self, heading: float):
        """The solution last flown from `heading` (dense if the fan is), or None."""
        seen = self._seen.get(heading)
        return None if seen is None else seen[2]

    def tracked(self, heading: float, t: float, within: float, until: float | None = None):
        """The approach of `heading` continuing one at time ≈ `t`, or None."""
        return nearest(self.approaches(heading, until), t, within)

    def root(
        self,
        a: float,
        b: float,
        ta: float,
        tb: float,
        xtol: float,
        until: float | None = None,
        record: list | None = None,
    ) -> tuple[float, Approach] | None:
        """(heading, approach) in [a, b] where the approach at time `ta` at `a`, `tb` at
        `b`, followed by continuity, passes through the target; None if its miss does
        not change sign. Each heading evaluated follows the approach nearest in time to
        the one followed at the nearest heading evaluated before (so the steps of
        Brent's method, which close in on the root, follow it ever more closely).
        `record` (a list) receives every (heading, miss) evaluated."""
        known: dict[float, Approach | float] = {a: ta, b: tb}

        def follow(h: float) -> float:
            ref = known[min(known, key=lambda k: abs(k - h))]
            found = nearest(self.approaches(h, until), ref if isinstance(ref, float) else ref.t)
            if found is not None:
                known[h] = found
            value = math.nan if found is None else found.miss
            if record is not None:
                record.append((h, value))
            return value

        ma, mb = follow(a), follow(b)
        if not (ma * mb <= 0):  # the same sign at both ends, or lost at one (NaN)
            return None
        try:
            h = brentq(follow, a, b, xtol=xtol, rtol=8.9e-16, maxiter=100)
        except (ValueError, RuntimeError):  # the approach was lost
            return None
        if not isinstance(known.get(h), Approach):
            follow(h)
        hit = known.get(h)
        return (h, hit) if isinstance(hit, Approach) else None
