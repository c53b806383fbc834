"""The exact route of the structure a collocation found: extremals and boundary arcs.

A time-optimal route round no-fly zones is a chain of extremals of the steering law
(`solvers.shooting.zermelo_geometry`), joined where they meet a zone:

- a circle (or an edge, met mid-way): the extremal touches it tangentially, the route
  rides the boundary (the heading that keeps the ground velocity along it) and leaves it
  tangentially, the heading continuous;
- a polygon's corner: the extremal ends at the corner and the next one sets out from it
  with a heading of its own; between two corners the route may ride the edge.

`structure` reads the chain off the collocation's route (which boundaries it runs
along, in order, and when); `polish` solves the chain's junction conditions (on the
circle and tangent, at the corner, past the edge's corner, at the target) for the
free headings and the arcs' durations by least squares, every arc flown by
`dop853.integrate` at rtol 1e-12. The answer's heading law is that of the flown chain,
so the verification re-flies a route exact to the integration's accuracy, where the
collocation's own would be good only to its discretisation (and, at a corner, to the
rounding of its polygon constraint).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
from scipy.optimize import least_squares

from ....shooting.dop853 import integrate
from .frame import PlaneFrame, RideFailed

RTOL = 1e-12
STRUCTURE_SHARE = 2e-3
"""A route runs along a circle or an edge where it is within this share of the zone's
size of it (a free arc near a junction is within it only over ~6 % of the radius)."""
CORNER_SHARE = 0.08
"""… and turns round a corner where it passes within this share of the zone's size:
the collocation's polygon constraint rounds a corner by up to 0.15 ε = 0.3 %."""
JUNCTION_SHARE = 1e-2
"""The junction's time is guessed where the route first (last) comes within this share
of the structure threshold of the boundary."""


@dataclass
class Segment:
    """One arc of the chain: an extremal ``"E"`` or a ride ``"R"`` along `curve`."""

    kind: str
    curve: Any = None
    corner_in: np.ndarray | None = None
    """Where the arc starts, when that is a corner (an extremal then has a free
    heading)."""
    corner_out: np.ndarray | None = None
    """A ride's end corner."""
    duration: float = 0.0
    heading: Any = None
    """The initial heading of an extremal whose heading is free (start or corner)."""
    label: str = ""

    @property
    def free_heading(self) -> bool:
        return self.kind == "E" and self.heading is not None


@dataclass
class Chain:
    segments: list[Segment]
    description: str = ""
    flown: list = field(default_factory=list)


def structure(fr: PlaneFrame, t: np.ndarray, P: np.ndarray, heading: np.ndarray) -> Chain:
    """The chain of the collocation's route P (n × dim) at times t, its headings (rad)."""
    features = _features(fr, t, P)
    segments: list[Segment] = [Segment("E", heading=float(heading[0]))]
    times = [0.0]
    labels = []

    def heading_after(k: int) -> float:
        # the heading a little after the junction (at a corner it jumps)
        j = min(len(t) - 1, k + max(2, len(t) // 100))
        return float(np.interp(0.5 * (t[k] + t[j]), t, heading))

    i = 0
    while i < len(features):
        kind, zone, j, k0, k1 = features[i]
        name = f"obstacles[{zone.index}]"
        if kind == "circle":
            dP = np.gradient(P[k0 : k1 + 1], axis=0)
            direction = fr.circle_direction(zone, P[k0 : k1 + 1], dP)
            entry, leave = _junctions(fr, zone, t, P, k0, k1)
            segments.append(Segment("R", fr.circle_curve(zone, direction), label=name))
            times += [entry, leave]
            segments.append(Segment("E"))
            labels.append(f"round {name}")
            i += 1
            continue
        if kind == "corner":
            corner = zone.corners[j]
            n = len(zone.corners)
            k = k0 + int(np.argmin(fr.corner_distance(zone, j, P[k0 : k1 + 1])))
            times.append(float(t[k]))
            labels.append(f"{name} corner {j}")
            # a ride along the edge to the neighbouring corner, when the route runs on
            nxt = features[i + 1] if i + 1 < len(features) else None
            while (
                nxt is not None
                and nxt[0] == "corner"
                and nxt[1] is zone
                and nxt[2] in ((j + 1) % n, (j - 1) % n)
                and _along_edge(fr, zone, j, nxt[2], P[k1 : nxt[3] + 1])
            ):
                j2 = nxt[2]
                curve = (
                    fr.edge_curve(zone, j, 1) if j2 == (j + 1) % n else fr.edge_curve(zone, j2, -1)
                )
                k2 = nxt[3] + int(np.argmin(fr.corner_distance(zone, j2, P[nxt[3] : nxt[4] + 1])))
                segments.append(
                    Segment(
                        "R",
                        curve,
                        corner_in=corner,
                        corner_out=zone.corners[j2],
                        label=f"{name} edge {min(j, j2)}–{max(j, j2)}",
                    )
                )
                times.append(float(t[k2]))
                labels.append(f"{name} corner {j2}")
                corner, j, k = zone.corners[j2], j2, k2
                i += 1
                nxt = features[i + 1] if i + 1 < len(features) else None
            segments.append(Segment("E", corner_in=corner, heading=heading_after(k)))
            i += 1
            continue
        # an edge met mid-way (a curved extremal in wind): ride it, leave tangentially
        dP = np.gradient(P[k0 : k1 + 1], axis=0)
        a, b = zone.corners[j], zone.corners[(j + 1) % len(zone.corners)]
        direction = 1 if float(np.sum(dP @ (b - a))) >= 0 else -1
        entry, leave = _junctions(fr, zone, t, P, k0, k1, edge=j)
        segments.append(Segment("R", fr.edge_curve(zone, j, direction), label=name))
        times += [entry, leave]
        segments.append(Segment("E"))
        labels.append(f"along {name} edge {j}")
        i += 1
    times.append(float(t[-1]))
    durations = np.maximum(np.diff(times), 0.0)
    for seg, d in zip(segments, durations, strict=True):
        seg.duration = float(d)
    return Chain(segments, ", ".join(labels) if labels else "no zone touched")


def _features(fr, t, P) -> list[tuple]:
    """(kind, zone, corner or edge, first, last sample) of each boundary the route runs
    along or corner it turns round, in order."""
    found = []
    for zone in fr.zones:
        if zone.kind == "circle":
            near = fr.clearance(zone, P) < STRUCTURE_SHARE * zone.size
            found += [("circle", zone, -1, a, b) for a, b in _runs(near)]
            continue
        n = len(zone.corners)
        corner_near = np.zeros(len(P), bool)
        for j in range(n):
            if not zone.convex[j]:
                continue
            near = fr.corner_distance(zone, j, P) < CORNER_SHARE * zone.size
            corner_near |= near
            found += [("corner", zone, j, a, b) for a, b in _runs(near)]
        for j in range(n):
            near = (fr.edge_distance(zone, j, P) < STRUCTURE_SHARE * zone.size) & ~corner_near
            found += [("edge", zone, j, a, b) for a, b in _runs(near)]
    found.sort(key=lambda f: (f[3], f[4]))
    # an edge run between two corners is the ride between them (found by the corners)
    out = []
    for f in found:
        if f[0] == "edge" and _between_corners(f, found):
            continue
        out.append(f)
    return out


def _between_corners(edge, found) -> bool:
    _, zone, j, a, b = edge
    n = len(zone.corners)
    ends = {j, (j + 1) % n}
    before = [f for f in found if f[0] == "corner" and f[1] is zone and f[4] <= a + 1]
    after = [f for f in found if f[0] == "corner" and f[1] is zone and f[3] >= b - 1]
    return bool(before and after and before[-1][2] in ends and after[0][2] in ends)


def _along_edge(fr, zone, j1, j2, P) -> bool:
    """Whether the route between corners j1 and j2 runs along their edge."""
    n = len(zone.corners)
    j = j1 if j2 == (j1 + 1) % n else j2
    if len(P) < 3:
        return True
    return bool(np.max(fr.edge_distance(zone, j, P)) < CORNER_SHARE * zone.size)


def _runs(mask: np.ndarray) -> list[tuple[int, int]]:
    """(first, last) index of each run of True."""
    out, start = [], None
    for k, m in enumerate(mask):
        if m and start is None:
            start = k
        elif not m and start is not None:
            out.append((start, k - 1))
            start = None
    if start is not None:
        out.append((start, len(mask) - 1))
    return out


def _junctions(fr, zone, t, P, k0, k1, edge=None) -> tuple[float, float]:
    clear = (
        fr.edge_distance(zone, edge, P[k0 : k1 + 1])
        if edge is not None
        else np.abs(fr.clearance(zone, P[k0 : k1 + 1]))
    )
    close = np.nonzero(clear < JUNCTION_SHARE * STRUCTURE_SHARE * zone.size)[0]
    if len(close) == 0:
        k = k0 + int(np.argmin(clear))
        return float(t[k]), float(t[k])
    return float(t[k0 + close[0]]), float(t[k0 + close[-1]])


# -- the chain's shooting -----------------------------------------------------------------


class _Flown:
    """One flown arc: its time span and the dense solution (None: zero length)."""

    def __init__(self, seg: Segment, t0: float, t1: float, sol, start: tuple):
        self.seg, self.t0, self.t1, self.sol, self.start = seg, t0, t1, sol, start

    def state(self, t: float) -> np.ndarray:
        if self.sol is None:
            return np.array(self.start)
        return np.asarray(self.sol(min(max(t, self.t0), self.t1)))

    def end(self) -> np.ndarray:
        return self.state(self.t1)


def _unknowns(chain: Chain) -> tuple[np.ndarray, np.ndarray, list]:
    x, lower, layout = [], [], []
    for i, seg in enumerate(chain.segments):
        if seg.free_heading:
            x.append(seg.heading)
            lower.append(-np.inf)
            layout.append((i, "heading"))
        x.append(seg.duration)
        lower.append(0.0)
        layout.append((i, "duration"))
    return np.array(x, float), np.array(lower), layout


def _assign(chain: Chain, x: np.ndarray, layout) -> None:
    for value, (i, what) in zip(x, layout, strict=True):
        setattr(chain.segments[i], what, float(value))


def fly(fr: PlaneFrame, chain: Chain, dense: bool = False) -> tuple[np.ndarray, list]:
    """Fly the chain: the junction residuals (m, and m/s × the time scale) and the flown
    arcs."""
    segs = chain.segments
    time_scale = fr.length / fr.V
    residuals: list[float] = []
    flown: list[_Flown] = []
    t = 0.0
    position = fr.start
    direction = None  # the heading carried out of a ride
    for i, seg in enumerate(segs):
        t1 = t + max(seg.duration, 0.0)
        if seg.kind == "E":
            p0 = seg.corner_in if seg.corner_in is not None else position
            if seg.free_heading:
                y0 = fr.extremal_state(p0, seg.heading)
            else:
                y0 = fr.extremal_state_from_direction(p0, direction)
            sol = _integrate(fr.geometry.rhs, t, t1, y0, dense)
            arc = _Flown(seg, t, t1, sol.sol if sol is not None else None, y0)
            end = np.array(sol.y) if sol is not None else np.array(y0)
            position = end[: fr.dim]
            nxt = segs[i + 1] if i + 1 < len(segs) else None
            if nxt is None:
                residuals += list(fr.residual_at(position, fr.target))
            elif nxt.kind == "R" and nxt.corner_in is None:
                v = fr.extremal_velocity(t1, tuple(end))
                lv = fr.level(nxt.curve, position, v)
                residuals += [lv[0], lv[1] * time_scale]
            else:
                corner = nxt.corner_in
                residuals += list(fr.residual_at(position, corner))
        else:
            p0 = seg.corner_in if seg.corner_in is not None else position
            y0 = tuple(map(float, p0))
            sol = _integrate(fr.ride_rhs(seg.curve), t, t1, y0, dense)
            arc = _Flown(seg, t, t1, sol.sol if sol is not None else None, y0)
            position = np.array(sol.y) if sol is not None else np.array(y0)
            if seg.corner_out is not None:
                residuals.append(fr.along(seg.curve, position, seg.corner_out))
                position = seg.corner_out
            else:
                direction = fr.ride_direction(seg.curve, t1, position)
        flown.append(arc)
        t = t1
    return np.array(residuals, float), flown


def _integrate(rhs, t0, t1, y0, dense):
    if t1 <= t0:
        return None
    sol = integrate(rhs, (t0, t1), y0, rtol=RTOL, atol=RTOL, dense_output=dense)
    if sol.status < 0:
        raise RideFailed(f"an arc could not be flown past t = {sol.t:.6g} s")
    return sol


def polish(fr: PlaneFrame, chain: Chain) -> tuple[Chain, float]:
    """The chain with its headings and durations solved; the largest residual (m)."""
    x0, lower, layout = _unknowns(chain)
    scales = np.array(
        [
            1.0 if what == "heading" else max(chain.segments[i].duration, 1e-3 * fr.length / fr.V)
            for i, what in layout
        ]
    )

    def residual(z):
        _assign(chain, z * scales, layout)
        try:
            r, _ = fly(fr, chain)
        except (RideFailed, ArithmeticError, ValueError):
            return np.full(len(x0), 1e3 * fr.length)
        if not np.all(np.isfinite(r)):
            return np.full(len(x0), 1e3 * fr.length)
        return r / fr.length

    fit = least_squares(
        residual,
        x0 / scales,
        bounds=(lower / scales, np.full(len(x0), np.inf)),
        method="trf",
        xtol=1e-15,
        ftol=1e-15,
        gtol=1e-15,
        max_nfev=200 * len(x0),
        diff_step=1e-8,
    )
    _assign(chain, fit.x * scales, layout)
    r, flown = fly(fr, chain, dense=True)
    chain.flown = flown
    return chain, float(np.max(np.abs(r))) if r.size else 0.0


def laws(fr: PlaneFrame, chain: Chain):
    """(heading(t), position(t)) of the flown chain: the heading in rad (the frame's
    convention), the position as the frame's array."""
    arcs = chain.flown
    ends = np.array([a.t1 for a in arcs])

    def arc_at(t: float) -> _Flown:
        k = int(np.searchsorted(ends, t, side="left"))
        return arcs[min(k, len(arcs) - 1)]

    def heading_scalar(t: float) -> float:
        a = arc_at(t)
        y = a.state(t)
        if a.seg.kind == "E":
            return fr.extremal_heading(y)
        p = y[: fr.dim]
        return fr.heading_of_direction(fr.ride_direction(a.seg.curve, t, p), p)

    def position_scalar(t: float) -> np.ndarray:
        return arc_at(t).state(t)[: fr.dim]

    def heading(t):
        if np.ndim(t) == 0:
            return heading_scalar(float(t))
        return np.array([heading_scalar(float(s)) for s in np.ravel(t)]).reshape(np.shape(t))

    def position(t):
        return np.array([position_scalar(float(s)) for s in np.ravel(t)])

    return heading, position


def final_time(chain: Chain) -> float:
    return float(sum(max(seg.duration, 0.0) for seg in chain.segments))
