"""Where the fan's extremals pass through the target: brackets by continuity, refined
where neighbouring extremals disagree.

Neighbouring headings' closest approaches are paired by time (each other's nearest): a
pair whose signed misses differ in sign brackets a heading whose extremal passes through
the target, which `Fan.root` finds following that approach. Where an approach near the
target (closer than NEAR × the distance) has no partner on the neighbouring heading, or
one further than `Search.within` away in time, the extremals in between may do something
neither shows (gain a loop, pass the target on a new approach): the interval is halved,
and again, until every near approach before the cutoff (the fastest hit so far) is
continued on both sides, or the interval is MIN_WIDTH wide. A sampled heading whose
approach already hits the target (a symmetric extremal, flown exactly) is a candidate as
it is.
"""

from __future__ import annotations

import bisect
import math
from dataclasses import dataclass

from .zermelo_fan import Approach, Fan

NEAR = 0.75
"""Approaches closer than this fraction of the start–target distance must be continued on
both sides of an interval, or the interval is halved."""
MIN_WIDTH = 1e-4
"""Intervals (rad) are not halved below this width."""
MAX_FLIGHTS = 600
"""At most this many extremals are added to the fan by halving (a guard: each is one
flight at the loose tolerance)."""
SPURIOUS = 1e-3
"""A root whose approach still misses by more than this fraction of the length scale is
a jump of the approach, not a hit (the loose flights are good to ~1e-6)."""
EXACT = 1e-12
"""A sampled heading missing by less than this fraction of the length scale is a hit."""
PRUNE = 1.5
"""Brackets whose approaches both come later than this × the fastest candidate are not
solved (unless all extremals are wanted)."""
START = 0.05
"""Approaches born at the start (before this × the still-air time: the heading turns from
towards the target to away from it) need no partner."""


@dataclass
class Candidate:
    """A heading whose extremal passes through the target at time T (loose tolerance)."""

    T: float
    heading: float
    distance: float
    exact: bool = False
    """True if found as a sampled heading, not as a root between two."""
    accepted: bool | None = None
    """None until refined; then whether the refined hit met its tolerance."""
    refined: tuple | None = None
    """(T, heading, flight) of the refined hit, if accepted."""


def match(a: list[Approach], b: list[Approach]):
    """(pairs, unmatched of a, unmatched of b): approaches of two neighbouring headings
    that are each other's nearest in time."""
    pairs, used_a, used_b = [], set(), set()
    for i, x in enumerate(a):
        if not b:
            break
        j = min(range(len(b)), key=lambda k: abs(b[k].t - x.t))
        back = min(range(len(a)), key=lambda k: abs(a[k].t - b[j].t))
        if back == i:
            pairs.append((x, b[j]))
            used_a.add(i)
            used_b.add(j)
    lost_a = [x for i, x in enumerate(a) if i not in used_a]
    lost_b = [y for j, y in enumerate(b) if j not in used_b]
    return pairs, lost_a, lost_b


class Search:
    """A fan of `size` headings over the circle, refined where it disagrees."""

    def __init__(self, fan: Fan, size: int, within: float, xtol: float) -> None:
        self.fan, self.within, self.xtol = fan, within, xtol
        self.scale = max(fan.geometry.distance, 1.0)
        self.headings = [2 * math.pi * i / size for i in range(size)]
        self._added = 0
        self._found: dict[tuple, Candidate | None] = {}
        self._sampled: dict[float, list[Candidate]] = {}
        self._jumps: set[tuple[float, float]] = set()

    def _intervals(self):
        h = self.headings
        for i in range(len(h)):
            a = h[i]
            b = h[i + 1] if i + 1 < len(h) else h[0] + 2 * math.pi
            yield a, b

    def _approaches(self, heading: float) -> list[Approach]:
        return self.fan.approaches(heading % (2 * math.pi))

    def _brackets(self):
        """(a, b, x, y): paired approaches x at a, y at b whose misses differ in sign."""
        for a, b in self._intervals():
            pairs, _, _ = match(self._approaches(a), self._approaches(b))
            yield from ((a, b, x, y) for x, y in pairs if x.miss * y.miss <= 0)

    def _root(self, a: float, b: float, x: Approach, y: Approach) -> Candidate | None:
        """The candidate of one bracket (solved once)."""
        key = (a, b, x.t, y.t)
        if key not in self._found:
            self._found[key] = None
            found = self.fan.root(a, b, x.t, y.t, self.xtol)
            if found is not None:
                h, hit = found
                if hit.distance <= SPURIOUS * self.scale:
                    self._found[key] = Candidate(hit.t, h % (2 * math.pi), hit.distance)
                else:  # the approach jumps in between: look closer
                    self._jumps.add((a, b))
        return self._found[key]

    def _exact(self, heading: float) -> list[Candidate]:
        if heading not in self._sampled:
            self._sampled[heading] = [
                Candidate(x.t, heading, x.distance, exact=True)
                for x in self._approaches(heading)
                if x.distance <= EXACT * self.scale
            ]
        return self._sampled[heading]

    def candidates(self, every: bool = False) -> list[Candidate]:
        """The candidates of the fan as it stands, fastest first: the brackets solved in
        the order of their approaches' times, up to PRUNE × the fastest candidate not
        rejected (all of them if `every`)."""
        out = [c for h in self.headings for c in self._exact(h)]
        best = min((c.T for c in out if c.accepted is not False), default=math.inf)
        for a, b, x, y in sorted(self._brackets(), key=lambda k: min(k[2].t, k[3].t)):
            if not every and min(x.t, y.t) > PRUNE * best:
                break
            c = self._root(a, b, x, y)
            if c is not None:
                out.append(c)
                if c.accepted is not False:
                    best = min(best, c.T)
        return sorted(out, key=lambda c: c.T)

    def _disagrees(self, a: float, b: float, cutoff: float) -> bool:
        if (a, b) in self._jumps:
            return True
        pairs, lost_a, lost_b = match(self._approaches(a), self._approaches(b))
        near = NEAR * self.fan.geometry.distance

        start = START * self.fan.geometry.still_time

        def close(x: Approach) -> bool:
            return start < x.t < cutoff and x.distance < near

        jumps = [x for p in pairs if abs(p[1].t - p[0].t) > self.within for x in p]
        return any(close(x) for x in lost_a + lost_b + jumps)

    def refine(self, cutoff) -> None:
        """Halve the intervals whose neighbours disagree before `cutoff()` (re-read after
        each round: new candidates lower it), until none does."""
        while self._added < MAX_FLIGHTS:
            limit = cutoff()
            split = [
                0.5 * (a + b)
                for a, b in self._intervals()
                if b - a > MIN_WIDTH and self._disagrees(a, b, limit)
            ]
            if not split:
                return
            for h in split[: MAX_FLIGHTS - self._added]:
                bisect.insort(self.headings, h % (2 * math.pi))
                self._added += 1
