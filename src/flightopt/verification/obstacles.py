"""Whether a re-simulated route enters a no-fly zone (`problem.obstacles`).

The route is the verifier's own flight (its dense output `path(t)`), sampled at the
given times. A sample inside a zone by more than the tolerance is an entry. Between
samples the route is a chord (a great-circle arc on the sphere): a chord that cuts into
a zone deeper than the tolerance — through a circle, or across a polygon's edge — is
split at the flight's midpoint, and so on, until the pieces stay out, shrink below the
tolerance, or a point is found inside. So a thin corner between two samples is not
skipped, while a route that rides a boundary or turns round a corner (its chords cut the
zone only by their sagitta) passes.

The geometry is written here again, independently of the solvers' (`models.zones`):

- plane: a circle is the open disc; a polygon its interior (crossing number), the depth
  the distance to the nearest edge;
- sphere: a circle is the cap within `radius` (m along the surface) of its centre; a
  polygon's edges are great-circle arcs, tested in the gnomonic projection from the
  polygon's centre (where they are straight), the depth measured there (≥ the true
  depth, so the test errs on the side of an entry).
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from ..problems.obstacles import Circle

RELATIVE_TOLERANCE = 1e-9
"""A route may be inside a zone by this share of the length scale (at least 1 m × it):
it rides the boundary then, to the re-simulation's accuracy."""
SAMPLES = 4000
MAX_SPLITS = 60


def tolerance(problem) -> float:
    return RELATIVE_TOLERANCE * max(problem.distance, 1.0)


def check_zones(problem, arc, final_time: float, errors: dict, tolerances: dict) -> str | None:
    """The verifiers' check of a flown arc (`_flight.FlownArc`, positions first in its
    state) from 0 to `final_time`: records ``zone_entry`` (m) in `errors` and its
    tolerance, and returns the entry's message, or None (also without zones)."""
    if not problem.obstacles:
        return None
    times = np.linspace(0.0, final_time, SAMPLES + 1)
    steps = getattr(arc.solution, "ts", None)
    if steps is not None:
        times = np.concatenate([times, np.asarray(steps, float)])
    dim = 3 if hasattr(problem, "radius") else 2
    found = entered(problem, times, lambda t: np.asarray(arc.at(t))[:dim])
    tolerances["zone_entry"] = tolerance(problem)
    errors["zone_entry"] = 0.0 if found is None else found[1]
    return None if found is None else found[0]


def entered(problem, times, path: Callable) -> tuple[str, float] | None:
    """(message, depth in m) of the first entry of the route `path` into a zone of
    `problem`, or None when it keeps out. `path(t)` gives the flown positions at the
    times `t` (an array): (x, y) in m on the plane (2 × n), the unit vector on the
    sphere (3 × n)."""
    if not problem.obstacles:
        return None
    t = np.unique(np.asarray(times, float))
    P = np.asarray(path(t), float).T
    sphere = P.shape[1] == 3
    tol = tolerance(problem)
    first: tuple[float, int, float, np.ndarray] | None = None
    for i, zone in enumerate(problem.obstacles):
        shape = _Sphere(zone, problem.radius) if sphere else _Plane(zone)
        hit = _first_inside(shape, t, P, path, tol)
        if hit is not None and (first is None or hit[0] < first[0]):
            deepest = max(hit[1], float(np.max(shape.depth(P))))
            first = (hit[0], i, deepest, hit[2])
    if first is None:
        return None
    t_in, i, depth, p = first
    zone = problem.obstacles[i]
    kind = "circle" if isinstance(zone, Circle) else "polygon"
    if sphere:
        lat = math.degrees(math.atan2(p[2], math.hypot(p[0], p[1])))
        lon = math.degrees(math.atan2(p[1], p[0]))
        where = f"({lat:.6g}°, {lon:.6g}°)"
    else:
        where = f"({p[0]:.6g}, {p[1]:.6g}) m"
    return (
        f"the re-simulated route enters obstacles[{i}] (a {kind}) at t = {t_in:.6g} s, at "
        f"{where}, and reaches {depth:.3g} m inside it (tolerance {tol:.3g} m)",
        depth,
    )


def _first_inside(shape, t, P, path, tol):
    """(time, depth, position) of the first point found inside the zone, or None."""
    depth = shape.depth(P)
    inside = np.nonzero(depth > tol)[0]
    best = None
    if inside.size:
        k = int(inside[0])
        best = (float(t[k]), float(depth[k]), P[k])
    # chords between samples that cut the zone: split them until they keep out
    a_t, b_t, a_p, b_p = t[:-1], t[1:], P[:-1], P[1:]
    for _ in range(MAX_SPLITS):
        cut = shape.chord_cut(a_p, b_p, tol) & (b_t - a_t > 0)
        if best is not None:
            cut &= a_t < best[0]
        if not cut.any():
            break
        a_t, b_t, a_p, b_p = a_t[cut], b_t[cut], a_p[cut], b_p[cut]
        short = shape.length(a_p, b_p) <= tol
        a_t, b_t, a_p, b_p = a_t[~short], b_t[~short], a_p[~short], b_p[~short]
        if a_t.size == 0:
            break
        m_t = 0.5 * (a_t + b_t)
        m_p = np.asarray(path(m_t), float).T
        d = shape.depth(m_p)
        deep = np.nonzero(d > tol)[0]
        if deep.size:
            k = int(deep[np.argmin(m_t[deep])])
            if best is None or m_t[k] < best[0]:
                best = (float(m_t[k]), float(d[k]), m_p[k])
        a_t, b_t = np.r_[a_t, m_t], np.r_[m_t, b_t]
        a_p, b_p = np.r_[a_p, m_p], np.r_[m_p, b_p]
    return best


class _Plane:
    def __init__(self, zone) -> None:
        self.circle = isinstance(zone, Circle)
        if self.circle:
            self.c, self.r = np.array([zone.centre.x, zone.centre.y]), zone.radius
        else:
            self.corners = np.array([(p.x, p.y) for p in zone.points], float)

    def length(self, a, b):
        return np.hypot(*(b - a).T)

    def depth(self, P):
        """How far inside the zone each point is (m; ≤ 0 outside)."""
        if self.circle:
            return self.r - np.hypot(*(P - self.c).T)
        return _polygon_depth(P, self.corners)

    def chord_cut(self, a, b, tol):
        """Whether each chord a → b may cut into the zone by more than `tol`."""
        if self.circle:
            return self.r - _segment_distance(self.c, a, b) > tol
        return _crosses_edges(a, b, self.corners, tol)


class _Sphere:
    def __init__(self, zone, radius: float) -> None:
        self.R = radius
        self.circle = isinstance(zone, Circle)
        if self.circle:
            self.c, self.r = np.array(zone.centre.unit_vector()), zone.radius
            return
        corners = np.array([p.unit_vector() for p in zone.points])
        c = corners.sum(axis=0)
        self.c0 = c / np.linalg.norm(c)
        e1 = np.cross([0.0, 0.0, 1.0], self.c0)
        if np.linalg.norm(e1) < 1e-12:
            e1 = np.array([1.0, 0.0, 0.0])
        self.e1 = e1 / np.linalg.norm(e1)
        self.e2 = np.cross(self.c0, self.e1)
        self.flat = self._project(corners)

    def _project(self, s):
        w = s @ self.c0
        return np.stack([(s @ self.e1) / w, (s @ self.e2) / w], axis=1)

    def _front(self, s):
        return s @ self.c0 > 1e-3

    def length(self, a, b):
        return self.R * _angle(a, b)

    def depth(self, s):
        if self.circle:
            return self.r - self.R * _angle(s, self.c[None, :])
        out = np.full(len(s), -np.inf)
        front = self._front(s)
        if front.any():
            out[front] = self.R * _polygon_depth(self._project(s[front]), self.flat)
        return out

    def chord_cut(self, a, b, tol):
        if self.circle:
            return self.r - self.R * _arc_distance(self.c, a, b) > tol
        out = np.zeros(len(a), bool)
        front = self._front(a) & self._front(b)
        if front.any():
            out[front] = _crosses_edges(
                self._project(a[front]), self._project(b[front]), self.flat, tol / self.R
            )
        return out


def _angle(a, b):
    return np.arctan2(np.linalg.norm(np.cross(a, b), axis=-1), np.sum(a * b, axis=-1))


def _segment_distance(c, a, b):
    """The distance of the point c from each segment a → b (rows)."""
    d = b - a
    L2 = np.sum(d * d, axis=1)
    with np.errstate(divide="ignore", invalid="ignore"):
        s = np.where(L2 > 0, np.sum((c - a) * d, axis=1) / L2, 0.0)
    q = a + np.clip(s, 0.0, 1.0)[:, None] * d
    return np.hypot(*(c - q).T)


def _arc_distance(c, a, b):
    """The angle of the unit vector c from each minor great-circle arc a → b (rows)."""
    n = np.cross(a, b)
    norm = np.linalg.norm(n, axis=1)
    ok = norm > 0
    n[ok] /= norm[ok, None]
    foot = c[None, :] - (n @ c)[:, None] * n
    within = ok & (np.sum(np.cross(a, foot) * n, axis=1) >= 0)
    within &= np.sum(np.cross(foot, b) * n, axis=1) >= 0
    to_circle = np.arcsin(np.clip(np.abs(n @ c), 0.0, 1.0))
    ends = np.minimum(_angle(a, c[None, :]), _angle(b, c[None, :]))
    return np.where(within, to_circle, ends)


def _polygon_depth(P, corners):
    """Distance to the nearest edge inside the polygon, minus it outside."""
    n = len(corners)
    x, y = P[:, 0], P[:, 1]
    inside = np.zeros(len(P), bool)
    dist = np.full(len(P), np.inf)
    for j in range(n):
        (x1, y1), (x2, y2) = corners[j - 1], corners[j]
        crosses = (y1 > y) != (y2 > y)
        with np.errstate(divide="ignore", invalid="ignore"):
            xc = x1 + (y - y1) * (x2 - x1) / (y2 - y1)
        inside ^= crosses & (x < xc)
        a, b = corners[j - 1], corners[j]
        d = b - a
        s = np.clip(((P - a) @ d) / float(d @ d), 0.0, 1.0)
        dist = np.minimum(dist, np.hypot(*(P - a - s[:, None] * d).T))
    return np.where(inside, dist, -dist)


def _crosses_edges(a, b, corners, tol):
    """Whether each segment a → b crosses an edge of the polygon: its ends on either
    side of the edge's line by more than `tol`, and the edge's ends on either side of
    the segment's line."""
    out = np.zeros(len(a), bool)
    n = len(corners)
    for j in range(n):
        p, q = corners[j - 1], corners[j]
        e = q - p
        normal = np.array([e[1], -e[0]]) / math.hypot(e[0], e[1])
        da, db = (a - p) @ normal, (b - p) @ normal
        straddle = ((da > tol) & (db < -tol)) | ((da < -tol) & (db > tol))
        d = b - a
        cp = d[:, 0] * (p[1] - a[:, 1]) - d[:, 1] * (p[0] - a[:, 0])
        cq = d[:, 0] * (q[1] - a[:, 1]) - d[:, 1] * (q[0] - a[:, 0])
        out |= straddle & (cp * cq <= 0)
    return out
