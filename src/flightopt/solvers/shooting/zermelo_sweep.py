"""The first time the front of a Zermelo fan sweeps over the target: where to shoot.

Every point of the front at time t — the end points x(t; β0) of the extremals from all
initial headings β0 — is reachable at t, and at the minimum time T* the target lies on
the boundary of the reachable set, which is part of the front. So T* is the first time
the front passes over the target, and the extremals on either side of it there bracket
the fastest one. Looking for that crossing in time, rather than for sign changes of the
misses at numbered closest approaches, needs no count of approaches (a trap that passes
the target many times), no pairing of approaches across headings (a counter-current
band where their number jumps), and gives the candidates in time order: the first one
that the fine stage confirms is the answer.

The fan flies as arrays (`zermelo_isochrones._fly`: DOP853 on all headings at once) and
records the front at SAMPLES_PER_STILL_TIME times per still-air time. Between two
records, the target crosses the chord of neighbouring front points where its side of
the chord (the triple product with the normal at the target; on the plane the z axis)
changes sign and it lies on the chord (`_crossings`). A chord only stands for the front
when it is short: where a chord near the target is longer than RESOLUTION × the distance
before the first crossing, headings are added between its extremals (`_refine`), in
rounds, until every chord near the target is short, or MAX_HEADINGS or the finest
spacing is reached (then the bracket is still tried; the result says so).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .zermelo_geometry import SphereGeometry, geometry
from .zermelo_isochrones import _array_rhs, _fly

SAMPLES_PER_STILL_TIME = 8
"""Fronts recorded per still-air time: the crossing time is known to within this."""
RESOLUTION = 0.05
"""A chord near the target must be shorter than this × the start–target distance."""
MOVE = 0.15
"""Between two records the front may move at most this × the distance (90th
percentile), or the records are made closer (a wind much faster than the airspeed)."""
TINY = 10.0
"""A front whose chords are shorter than 1/TINY of its motion between two records counts
as crossing the target when the target lies within that motion of a chord."""
MAX_RECORDS = 2000
"""At most this many records of the front (a wind thousands of times the airspeed would
ask for more; the crossings are then only less well placed in time)."""
BROKEN = 0.5
"""A chord one of whose extremals stopped is split if the other end lies within this ×
the distance of the target."""
BROKEN_FINEST = 1e-4
"""... down to this width (rad): a stopped extremal's neighbourhood is looked at, not
resolved to the last digit (a tiny vortex core would take thousands of extremals)."""
MAX_HEADINGS = 1500
"""The fan is refined to at most this many extremals."""
FINEST = 1e-9
"""Headings are never split closer than this (rad)."""
MAX_ROUNDS = 40
ON_CHORD = 0.02
"""The target counts as on a chord within this fraction of its length beyond either end
(the crossing is interpolated linearly between two records)."""


@dataclass(frozen=True)
class Crossing:
    """The front passes over the target at about time `t`, between the extremals from
    headings `a` < `b` (rad; b may exceed 2π by a turn)."""

    t: float
    a: float
    b: float
    resolved: bool
    left: float = math.nan
    right: float = math.nan
    """The fan's headings before `a` and after `b` (unwrapped to lie around them): the
    crossing is interpolated between two records, so the hit may lie in a neighbouring
    chord when the target passes close to a front point."""
    """Whether the chord was short when it crossed (False: the refinement budget ran out
    first, and the chord may stand for a fold of the front)."""


class Sweep:
    """The fan as arrays: headings, and the fronts' points (3-vectors, m) at `times`."""

    def __init__(self, problem, window: float, size: int) -> None:
        self.shape = shape = geometry(problem)
        self.nfev = 0
        """Right-hand side evaluations, one per extremal and stage."""
        rhs = _array_rhs(shape)

        def counted(t, y):
            self.nfev += y.shape[-1]
            return rhs(t, y)

        self.rhs = counted
        self.stops = [e for e in shape.events[1:] if getattr(e, "terminal", False)]
        self.distance = shape.distance
        if isinstance(shape, SphereGeometry):
            self._scale, self._dims = shape.radius, 3
            self.target = shape.radius * np.array(problem.target.unit_vector())
            self.normal = np.array(problem.target.unit_vector())
        else:
            self._scale, self._dims = 1.0, 2
            self.target = np.array([problem.target.x, problem.target.y, 0.0])
            self.normal = np.array([0.0, 0.0, 1.0])
        self.headings = 2 * math.pi * np.arange(size) / size
        self.flown = size
        self.until = math.inf
        """New headings are flown to here only (the first resolved crossing, and a bit)."""
        # records by the still-air time, or finer for a short window (a fast wind)
        dt = min(shape.still_time, window / 1.5) / SAMPLES_PER_STILL_TIME
        for _ in range(4):  # records close enough that the front moves little between them
            self.times = dt * np.arange(1, max(2, math.ceil(window / dt)) + 1)
            self.points = self._fly(self.headings)
            step = np.linalg.norm(np.diff(self.points, axis=0), axis=-1)
            moved = float(np.nanpercentile(step, 90)) if np.isfinite(step).any() else 0.0
            if not moved > MOVE * self.distance or self.times.size >= MAX_RECORDS:
                break
            dt = max(dt * max(0.05, MOVE * self.distance / moved), window / MAX_RECORDS)

    def _fly(self, headings: np.ndarray) -> np.ndarray:
        """(count, n, 3) front points of the extremals from `headings`, m (NaN after
        `until`)."""
        y0 = np.array([self.shape.initial(float(a)) for a in headings]).T
        n = int(np.searchsorted(self.times, self.until, side="right"))
        times = self.times[: max(2, min(n + 2, self.times.size))]
        states = _fly(self.rhs, self.stops, y0, times)
        xyz = np.full((self.times.size, headings.size, 3), np.nan)
        xyz[: times.size] = 0.0
        xyz[: times.size, :, : self._dims] = np.moveaxis(states[: self._dims], 0, -1) * self._scale
        return xyz

    def _chords(self):
        """(P, Q, a, b): the chords between neighbouring headings (cyclically)."""
        P, Q = self.points, np.roll(self.points, -1, axis=1)
        a = self.headings
        b = np.append(self.headings[1:], self.headings[0] + 2 * math.pi)
        return P, Q, a, b

    def crossings(self) -> list[Crossing]:
        """Every time a chord passes over the target, in time order."""
        P, Q, a, b = self._chords()
        left = np.roll(a, 1)
        left[0] -= 2 * math.pi
        right = np.roll(b, -1)
        right[-1] += 2 * math.pi
        chord = Q - P
        side = np.einsum("kjc,c->kj", np.cross(chord, self.target - P), self.normal)
        s0, s1 = side[:-1], side[1:]
        with np.errstate(all="ignore"):
            flips = np.argwhere((s0 * s1 <= 0) & ((s0 != 0) | (s1 != 0)))
        out = []
        length = np.linalg.norm(chord, axis=-1)
        for k, j in flips.tolist():
            tau = s0[k, j] / (s0[k, j] - s1[k, j])
            p = P[k, j] + tau * (P[k + 1, j] - P[k, j])
            q = Q[k, j] + tau * (Q[k + 1, j] - Q[k, j])
            d = q - p
            n2 = float(d @ d)
            if not (n2 > 0 and np.all(np.isfinite(d))):
                continue
            u = float((self.target - p) @ d) / n2
            # the chord is interpolated in time: where the front moves further than its
            # own size between records (a wind far faster than the airspeed), the target
            # may lie off the interpolated chord by up to that motion
            moved = max(
                float(np.linalg.norm(P[k + 1, j] - P[k, j])),
                float(np.linalg.norm(Q[k + 1, j] - Q[k, j])),
            )
            off = float(np.linalg.norm(p + min(max(u, 0.0), 1.0) * d - self.target))
            tiny = moved > TINY * max(length[k, j], length[k + 1, j])
            if -ON_CHORD <= u <= 1 + ON_CHORD or (tiny and off <= moved):
                t = self.times[k] + tau * (self.times[k + 1] - self.times[k])
                short = max(length[k, j], length[k + 1, j]) <= RESOLUTION * self.distance
                out.append(
                    Crossing(
                        float(t),
                        float(a[j]),
                        float(b[j]),
                        bool(short),
                        float(left[j]),
                        float(right[j]),
                    )
                )
        # the target on a front point (a symmetric extremal through it, flown exactly)
        hits = np.argwhere(np.linalg.norm(P - self.target, axis=-1) <= 1e-12 * self.distance)
        for k, j in hits.tolist():
            h = float(a[j])
            out.append(Crossing(float(self.times[k]), h, h, True, float(left[j]), float(right[j])))
        return sorted(out, key=lambda c: c.t)

    def refine(self) -> bool:
        """Add headings inside the chords near the target that are too long, before the
        first resolved crossing; False when none needed it (or the budget is spent)."""
        first = next((c.t for c in self.crossings() if c.resolved), math.inf)
        self.until = first
        P, Q, a, b = self._chords()
        before = self.times <= first + self.times[0]
        chord = (Q - P)[before]
        length = np.linalg.norm(chord, axis=-1)
        # distance from the target to each chord (as a segment)
        with np.errstate(all="ignore"):
            u = np.clip(np.einsum("kjc,kjc->kj", self.target - P[before], chord) / length**2, 0, 1)
            gap = np.linalg.norm(P[before] + u[..., None] * chord - self.target, axis=-1)
        too_long = (length > RESOLUTION * self.distance) & (gap < 2 * length)
        # a chord with a stopped extremal at one end (drawn into a vortex, out of a grid)
        # near the target: its other neighbours must show what happens in between
        near = [
            np.linalg.norm(X[before] - self.target, axis=-1) < BROKEN * self.distance
            for X in (P, Q)
        ]
        broken = (np.isnan(length)) & (
            (near[0] & np.isnan(Q[before, :, 0])) | (near[1] & np.isnan(P[before, :, 0]))
        )
        width = b - a
        too_long = (np.nan_to_num(too_long).astype(bool) & (width > FINEST)) | (
            broken & (width > BROKEN_FINEST)
        )
        wanted = np.flatnonzero(too_long.any(axis=0))
        room = MAX_HEADINGS - self.flown
        if wanted.size == 0 or room <= 0:
            return False
        worst = np.nanmax(np.where(too_long, np.nan_to_num(length, nan=0.0), 0.0), axis=0)[wanted]
        parts = np.clip(np.ceil(worst / (RESOLUTION * self.distance)), 2, 8).astype(int)
        new = [
            a[j] + (b[j] - a[j]) * i / m
            for j, m in zip(wanted.tolist(), parts.tolist(), strict=True)
            for i in range(1, m)
        ][:room]
        headings = np.mod(np.array(new), 2 * math.pi)
        self.points = np.concatenate([self.points, self._fly(headings)], axis=1)
        self.headings = np.concatenate([self.headings, headings])
        order = np.argsort(self.headings, kind="stable")
        self.headings, self.points = self.headings[order], self.points[:, order]
        self.flown += headings.size
        return True


def sweep(problem, window: float, size: int) -> tuple[list[Crossing], Sweep]:
    """The crossings of the front over the target within `window` (s), in time order,
    from a fan of `size` headings refined near the target."""
    fan = Sweep(problem, window, size)
    for _ in range(MAX_ROUNDS):
        if not fan.refine():
            break
    return fan.crossings(), fan
