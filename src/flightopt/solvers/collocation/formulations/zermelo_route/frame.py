"""The frame a Zermelo route with no-fly zones lives in: the plane or the sphere.

Positions are arrays: (x, y) in m on the plane, the unit vector s on the sphere. A frame
knows the zones (their clearance, a push out of them, their corners and edges), how
the vehicle rides a zone's boundary (the heading that keeps the ground velocity along
it), and how an extremal of the steering law starts and where it is
(`solvers.shooting.zermelo_geometry` flies it). Every length it returns is in m.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from .....models import zones as Z
from .....problems.obstacles import Circle
from .....problems.zermelo_sphere import ZermeloSphere
from ....shooting import zermelo_sphere_flight as sphere_flight
from ....shooting.zermelo_geometry import geometry


class RideFailed(ArithmeticError):
    """The wind across a zone's boundary is stronger than the airspeed: it cannot be
    ridden."""


@dataclass(frozen=True)
class Curve:
    """A boundary to ride: a circle (`centre`, `radius`) or an edge's line (`a`, `b`,
    travelled a → b for ``direction`` +1); `direction` +1 is anticlockwise round a
    circle (seen from outside the sphere)."""

    kind: str
    direction: int
    centre: Any = None
    radius: float = 0.0
    a: Any = None
    b: Any = None


@dataclass
class ZoneShape:
    """One zone, ready for the solver: its index in `problem.obstacles`, kind, size (m),
    and for a polygon its corners (anticlockwise on the plane; as given on the sphere,
    plus their gnomonic projection) and convex pieces."""

    index: int
    kind: str
    size: float
    centre: Any = None
    radius: float = 0.0
    corners: Any = None
    convex: Any = None
    """Whether each corner is convex (seen from outside: a route may turn round it)."""
    pieces: Any = None
    basis: Any = None
    flat: Any = None
    """The corners' gnomonic projection (sphere), anticlockwise."""


class PlaneFrame:
    dim = 2
    sphere = False

    def __init__(self, problem) -> None:
        self.problem = problem
        self.V = problem.airspeed
        self.length = max(problem.distance, 1.0)
        self.start, self.target = self.place(problem.start), self.place(problem.target)
        self.geometry = geometry(problem)
        self.zones = [self._shape(i, z) for i, z in enumerate(problem.obstacles)]

    def _shape(self, i, zone) -> ZoneShape:
        if isinstance(zone, Circle):
            centre: Any = zone.centre
            c = np.array([centre.x, centre.y], dtype=float)
            return ZoneShape(i, "circle", zone.radius, centre=c, radius=zone.radius)
        pts = Z.anticlockwise([(p.x, p.y) for p in zone.points])
        size = float(np.max(np.ptp(pts, axis=0)))
        return ZoneShape(
            i, "polygon", size, corners=pts, convex=_convex(pts), pieces=Z.triangulate(pts)
        )

    # -- positions ------------------------------------------------------------------
    def place(self, point: Any) -> np.ndarray:
        return np.array([point.x, point.y], float)

    def clearance(self, zone: ZoneShape, P: np.ndarray) -> np.ndarray:
        """Signed distance (m) of the positions P (n × dim) from the zone: > 0 outside."""
        if zone.kind == "circle":
            return np.hypot(P[:, 0] - zone.centre[0], P[:, 1] - zone.centre[1]) - zone.radius
        return Z.polygon_clearance(P, zone.corners)

    def corner_distance(self, zone, j, P) -> np.ndarray:
        q = zone.corners[j]
        return np.hypot(P[:, 0] - q[0], P[:, 1] - q[1])

    def edge_distance(self, zone, j, P) -> np.ndarray:
        pts = zone.corners
        return Z.segment_distance(P, pts[j], pts[(j + 1) % len(pts)])

    def push(self, zone: ZoneShape, P: np.ndarray, margin: float) -> np.ndarray:
        """P with the points within `margin` of the zone moved out to that margin."""
        P = P.copy()
        near = self.clearance(zone, P) < margin
        if not near.any():
            return P
        if zone.kind == "circle":
            r = P[near] - zone.centre
            n = np.hypot(r[:, 0], r[:, 1])
            r[n == 0] = (0.0, 1.0)
            n[n == 0] = 1.0
            P[near] = zone.centre + r / n[:, None] * (zone.radius + margin)
            return P
        return _detour(P, near, zone.corners, margin)

    def path_length(self, P: np.ndarray) -> float:
        return float(np.sum(np.hypot(*np.diff(P, axis=0).T)))

    def residual_at(self, p, q) -> np.ndarray:
        """p − q (m) in two components."""
        return np.asarray(p, float) - q

    # -- boundaries -------------------------------------------------------------------
    def circle_curve(self, zone: ZoneShape, direction: int) -> Curve:
        return Curve("circle", direction, centre=zone.centre, radius=zone.radius)

    def edge_curve(self, zone: ZoneShape, j: int, direction: int) -> Curve:
        pts = zone.corners
        return Curve("edge", direction, a=pts[j], b=pts[(j + 1) % len(pts)])

    def circle_direction(self, zone, P, dP) -> int:
        r = P - zone.centre
        return 1 if float(np.sum(r[:, 0] * dP[:, 1] - r[:, 1] * dP[:, 0])) >= 0 else -1

    def tangent(self, curve: Curve, p) -> np.ndarray:
        if curve.kind == "circle":
            r = p - curve.centre
            return curve.direction * np.array([-r[1], r[0]]) / math.hypot(r[0], r[1])
        e = curve.b - curve.a
        return curve.direction * e / math.hypot(e[0], e[1])

    def level(self, curve: Curve, p, v) -> np.ndarray:
        """(on the curve, moving along it), both m or m/s: zero where an extremal meets
        the boundary tangentially."""
        if curve.kind == "circle":
            r = p - curve.centre
            n = math.hypot(r[0], r[1])
            return np.array([n - curve.radius, (r @ v) / n])
        e = curve.b - curve.a
        normal = np.array([e[1], -e[0]]) / math.hypot(e[0], e[1])
        return np.array([normal @ (p - curve.a), normal @ v])

    def along(self, curve: Curve, p, q) -> float:
        """The distance (m) of p past q along the curve's tangent at q."""
        return float(self.tangent(curve, q) @ (np.asarray(p) - q))

    def wind(self, t, p) -> np.ndarray:
        u, v = self.problem.wind.velocity(float(p[0]), float(p[1]), t)
        return np.array([float(u), float(v)])

    def ride_direction(self, curve: Curve, t, p) -> np.ndarray:
        """The unit heading d that keeps the ground velocity along the curve, forward."""
        tau = self.tangent(curve, p)
        w = self.wind(t, p)
        nu = np.array([-tau[1], tau[0]])
        return _ride(self.V, tau, nu, w)

    def ride_rhs(self, curve: Curve):
        V = self.V

        def rhs(t, x, y):
            p = np.array([x, y])
            d = self.ride_direction(curve, t, p)
            w = self.wind(t, p)
            return (V * d[0] + w[0], V * d[1] + w[1])

        return rhs

    def heading_of_direction(self, d, p) -> float:
        return math.atan2(d[1], d[0])

    # -- extremals --------------------------------------------------------------------
    def extremal_state(self, p, heading: float) -> tuple[float, ...]:
        return (float(p[0]), float(p[1]), float(heading))

    def extremal_state_from_direction(self, p, d) -> tuple[float, ...]:
        return self.extremal_state(p, math.atan2(d[1], d[0]))

    def extremal_heading(self, state) -> float:
        return float(state[2])

    def extremal_velocity(self, t, state) -> np.ndarray:
        """The ground velocity, m/s."""
        return np.array(self.geometry.rhs(t, *state)[:2])

    # -- collocation's variables ----------------------------------------------------------
    def positions(self, states: Any) -> np.ndarray:
        """Positions from the collocation's (or the shooting's) named states."""
        return np.stack([np.asarray(states["x"], float), np.asarray(states["y"], float)], 1)

    def named(self, P: np.ndarray) -> dict:
        """The output's named states of positions P."""
        return {"x": P[:, 0].copy(), "y": P[:, 1].copy()}

    def heading_deg(self, heading: float) -> float:
        return math.degrees(heading) % 360.0


class SphereFrame(PlaneFrame):
    dim = 3
    sphere = True

    def __init__(self, problem: ZermeloSphere) -> None:
        self.R = problem.radius
        super().__init__(problem)

    def place(self, point: Any) -> np.ndarray:
        return np.array(point.unit_vector())

    def _shape(self, i, zone) -> ZoneShape:
        R = self.problem.radius
        if isinstance(zone, Circle):
            place: Any = zone.centre
            c = np.array(place.unit_vector())
            return ZoneShape(i, "circle", zone.radius, centre=c, radius=zone.radius)
        corners = np.array([p.unit_vector() for p in zone.points])
        basis = Z.gnomonic_basis(corners.sum(axis=0))
        flat = Z.gnomonic(corners, basis)
        if Z.signed_area(flat) < 0:
            corners, flat = corners[::-1].copy(), flat[::-1].copy()
        size = R * float(np.max(Z.angle_between(corners[:, None, :], corners[None, :, :])))
        return ZoneShape(
            i,
            "polygon",
            size,
            corners=corners,
            convex=_convex(flat),
            pieces=Z.triangulate(flat),
            basis=basis,
            flat=flat,
        )

    def clearance(self, zone, P):
        R = self.R
        if zone.kind == "circle":
            return R * Z.angle_between(P, zone.centre[None, :]) - zone.radius
        n = len(zone.corners)
        d = np.min(
            [Z.arc_distance(P, zone.corners[j], zone.corners[(j + 1) % n]) for j in range(n)],
            axis=0,
        )
        front = P @ zone.basis[0] > 0
        inside = np.zeros(len(P), bool)
        if front.any():
            inside[front] = Z.inside_polygon(Z.gnomonic(P[front], zone.basis), zone.flat)
        return R * np.where(inside, -d, d)

    def corner_distance(self, zone, j, P):
        return self.R * Z.angle_between(P, zone.corners[j][None, :])

    def edge_distance(self, zone, j, P):
        n = len(zone.corners)
        return self.R * Z.arc_distance(P, zone.corners[j], zone.corners[(j + 1) % n])

    def push(self, zone, P, margin):
        P = P.copy()
        near = self.clearance(zone, P) < margin
        if not near.any():
            return P
        if zone.kind == "circle":
            c = zone.centre
            s = P[near]
            k = s - (s @ c)[:, None] * c[None, :]
            n = np.linalg.norm(k, axis=1)
            k[n == 0] = _any_perpendicular(c)
            n[n == 0] = 1.0
            k /= n[:, None]
            a = (zone.radius + margin) / self.R
            P[near] = math.cos(a) * c[None, :] + math.sin(a) * k
            return P
        front = P @ zone.basis[0] > 0.1
        if not front[near].all():  # the route passes behind the polygon's hemisphere
            return P
        flat = Z.gnomonic(P[front], zone.basis)
        flat = _detour(flat, near[front], zone.flat, margin / self.R)
        P[front] = Z.from_gnomonic(flat, zone.basis)
        return P

    def path_length(self, P):
        return float(self.R * np.sum(Z.angle_between(P[:-1], P[1:])))

    def residual_at(self, s, q):
        e, n = _east_north(q)
        d = np.asarray(s, float) - q
        return self.R * np.array([d @ e, d @ n])

    def circle_direction(self, zone, P, dP):
        return 1 if float(np.sum(np.cross(zone.centre[None, :], P) * dP)) >= 0 else -1

    def tangent(self, curve, s):
        k = np.cross(curve.centre, s) if curve.kind == "circle" else np.cross(_pole(curve), s)
        return curve.direction * k / np.linalg.norm(k)

    def level(self, curve, s, v):
        R = self.R
        if curve.kind == "circle":
            c = curve.centre
            k = np.linalg.norm(np.cross(c, s))
            angle = math.atan2(k, float(c @ s))
            return np.array([R * angle - curve.radius, float(c @ v) / k])
        n = _pole(curve)
        return np.array([R * float(n @ s), float(n @ v)])

    def along(self, curve, s, q):
        return self.R * float(self.tangent(curve, q) @ (np.asarray(s) - q))

    def wind(self, t, s):
        lat, lon = math.atan2(s[2], math.hypot(s[0], s[1])), math.atan2(s[1], s[0])
        u, v = self.problem.wind.velocity(lat, lon, t)
        e, n = _east_north(s)
        return float(u) * e + float(v) * n

    def ride_direction(self, curve, t, s):
        tau = self.tangent(curve, s)
        nu = np.cross(s, tau)
        return _ride(self.V, tau, nu, self.wind(t, s))

    def ride_rhs(self, curve):
        V, R = self.V, self.R

        def rhs(t, sx, sy, sz):
            s = np.array([sx, sy, sz])
            d = self.ride_direction(curve, t, s)
            w = self.wind(t, s)
            g = (V * d + w) / R
            return (float(g[0]), float(g[1]), float(g[2]))

        return rhs

    def heading_of_direction(self, d, s) -> float:
        e, n = _east_north(s)
        return math.atan2(float(d @ e), float(d @ n))

    def extremal_state(self, s, heading):
        e, n = _east_north(s)
        d = math.sin(heading) * e + math.cos(heading) * n
        return (*map(float, s), *map(float, d))

    def extremal_state_from_direction(self, s, d):
        return (*map(float, s), *map(float, d))

    def extremal_heading(self, state):
        return float(sphere_flight.heading(*state))

    def extremal_velocity(self, t, state):
        return self.R * np.array(self.geometry.rhs(t, *state)[:3])

    def positions(self, states):
        lat, lon = (np.radians(np.asarray(states[k], float)) for k in ("lat", "lon"))
        return np.stack(Z.unit_vector(lat, lon), axis=1)

    def named(self, P):
        lat = np.degrees(np.arctan2(P[:, 2], np.hypot(P[:, 0], P[:, 1])))
        lon = np.degrees(np.arctan2(P[:, 1], P[:, 0]))
        return {"lat": lat, "lon": lon}


def frame(problem) -> PlaneFrame:
    """The frame of `problem`."""
    return SphereFrame(problem) if isinstance(problem, ZermeloSphere) else PlaneFrame(problem)


def _ride(V: float, tau, nu, w) -> np.ndarray:
    """d with V d + w = σ τ, σ > 0: the heading that holds the boundary."""
    cross = float(w @ nu)
    if abs(cross) >= V:
        raise RideFailed(f"the wind across the boundary ({abs(cross):.3g} m/s) beats the airspeed")
    sigma = float(w @ tau) + math.sqrt(V * V - cross * cross)
    if sigma <= 0:
        raise RideFailed("the wind along the boundary beats the airspeed")
    return (sigma * tau - w) / V


def _pole(curve: Curve) -> np.ndarray:
    n = np.cross(curve.a, curve.b)
    return n / np.linalg.norm(n)


def _east_north(s) -> tuple[np.ndarray, np.ndarray]:
    c = math.hypot(s[0], s[1])
    if c == 0:
        return np.array([0.0, 1.0, 0.0]), np.array([-s[2], 0.0, 0.0])
    return (
        np.array([-s[1] / c, s[0] / c, 0.0]),
        np.array([-s[2] * s[0] / c, -s[2] * s[1] / c, c]),
    )


def _any_perpendicular(c) -> np.ndarray:
    k = np.cross(c, [0.0, 0.0, 1.0])
    if np.linalg.norm(k) < 1e-12:
        k = np.array([1.0, 0.0, 0.0])
    return k / np.linalg.norm(k)


def _convex(pts: np.ndarray) -> np.ndarray:
    """Whether each corner of an anticlockwise polygon is convex."""
    prev, nxt = np.roll(pts, 1, axis=0), np.roll(pts, -1, axis=0)
    a, b = pts - prev, nxt - pts
    return a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0] > 0


def _detour(P: np.ndarray, near: np.ndarray, corners: np.ndarray, margin: float) -> np.ndarray:
    """The planar route P with each run of points near the polygon replaced by a walk
    round it, `margin` out: from where the run starts, past the corners on the shorter
    side, to where it ends (as many points as the run had)."""
    P = P.copy()
    n = len(corners)
    normals = []
    for j in range(n):
        d = corners[(j + 1) % n] - corners[j]
        normals.append(np.array([d[1], -d[0]]) / math.hypot(d[0], d[1]))
    offset = []
    for j in range(n):
        b = normals[j - 1] + normals[j]
        b = b / max(np.hypot(*b), 1e-12)
        offset.append(corners[j] + margin * b / max(float(b @ normals[j]), 0.2))
    mask = np.r_[False, near, False].astype(int)
    starts = np.nonzero(np.diff(mask) == 1)[0]
    ends = np.nonzero(np.diff(mask) == -1)[0] - 1
    for k0, k1 in zip(starts.tolist(), ends.tolist(), strict=True):
        _, ja = _foot(P[max(k0 - 1, 0)], corners)
        _, jb = _foot(P[min(k1 + 1, len(P) - 1)], corners)
        forward = [offset[(ja + 1 + m) % n] for m in range((jb - ja) % n)]
        backward = [offset[(ja - m) % n] for m in range((ja - jb) % n)]
        walks = [
            np.array([P[max(k0 - 1, 0)], *w, P[min(k1 + 1, len(P) - 1)]])
            for w in (forward, backward)
        ]
        lengths = [float(np.sum(np.hypot(*np.diff(w, axis=0).T))) for w in walks]
        walk = walks[int(np.argmin(lengths))]
        s = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(walk, axis=0).T))])
        q = np.linspace(0.0, s[-1], k1 - k0 + 3)[1:-1]
        P[k0 : k1 + 1] = np.stack([np.interp(q, s, walk[:, 0]), np.interp(q, s, walk[:, 1])], 1)
    return P


def _foot(p: np.ndarray, corners: np.ndarray) -> tuple[np.ndarray, int]:
    """The nearest point of the polygon's boundary to p, and its edge."""
    best, out = math.inf, (p, 0)
    n = len(corners)
    for j in range(n):
        a, b = corners[j], corners[(j + 1) % n]
        d = b - a
        s = min(max(float((p - a) @ d) / float(d @ d), 0.0), 1.0)
        q = a + s * d
        dist = math.hypot(*(p - q))
        if dist < best:
            best, out = dist, (q, j)
    return out
