"""The geometry of no-fly zones, as pure functions of coordinates.

Plane positions are (x, y) in m; sphere positions are unit vectors s (x towards 0°N 0°E,
z towards the north pole). The functions marked *symbolic* take NumPy arrays and CasADi
symbols alike (they are the zones' path constraints in a collocation); the others work
on NumPy arrays of floats.

A polygon is kept out as the union of convex pieces (an ear-clipping triangulation), each
by a smooth lower bound of the largest of its edges' signed distances (`smooth_max`): it
is ≤ the exact maximum everywhere, so a point that meets the smooth constraint is outside
the exact piece (conservative), equal to it on the bisector of a corner and within
ε²/(4D) of it at a distance D from the bisector.
"""

from __future__ import annotations

import math

import numpy as np

from . import _backend as B


def unit_vector(lat, lon):
    """*Symbolic*: the unit vector of latitude `lat`, longitude `lon` (radians)."""
    c = B.cos(lat)
    return c * B.cos(lon), c * B.sin(lon), B.sin(lat)


def smooth_max(a, b, eps: float):
    """*Symbolic*: a smooth lower bound of max(a, b): max − D ε²/(2S(D + S)), D = |a − b|,
    S = √(D² + ε²); equal to the max at a = b and as D → ∞, below it by at most 0.15 ε."""
    S = ((a - b) ** 2 + eps * eps) ** 0.5
    return 0.5 * (a + b + S - eps * eps / S)


def signed_area(points: np.ndarray) -> float:
    """Twice the signed area of a planar polygon (positive: anticlockwise)."""
    x, y = points[:, 0], points[:, 1]
    return float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))


def anticlockwise(points) -> np.ndarray:
    """The polygon's corners as an (n, 2) array in anticlockwise order, repeated corners
    dropped."""
    pts = np.asarray(points, float)
    keep = [p for i, p in enumerate(pts) if not np.allclose(p, pts[i - 1], rtol=0, atol=0)]
    pts = np.array(keep)
    return pts if signed_area(pts) > 0 else pts[::-1].copy()


def triangulate(points) -> list[np.ndarray]:
    """Ear clipping of a simple planar polygon: triangles (3 × 2 arrays, anticlockwise)
    whose union is the polygon."""
    pts = anticlockwise(points)
    index = list(range(len(pts)))
    triangles: list[np.ndarray] = []

    def cross(o, a, b):
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    guard = 0
    while len(index) > 3 and guard < 10 * len(pts) ** 2:
        guard += 1
        n = len(index)
        for k in range(n):
            i0, i1, i2 = index[k - 1], index[k], index[(k + 1) % n]
            a, b, c = pts[i0], pts[i1], pts[i2]
            if cross(a, b, c) <= 0:  # a reflex (or flat) corner is no ear
                continue
            others = [pts[j] for j in index if j not in (i0, i1, i2)]
            if any(
                cross(a, b, p) >= 0 and cross(b, c, p) >= 0 and cross(c, a, p) >= 0 for p in others
            ):
                continue
            triangles.append(np.array([a, b, c]))
            index.pop(k)
            break
        else:  # no ear: a degenerate polygon; keep what is left as one piece
            break
    triangles.append(pts[index])
    return triangles


def edges(points: np.ndarray) -> list[tuple[np.ndarray, np.ndarray, np.ndarray]]:
    """(a, b, outward unit normal) of each edge of an anticlockwise planar polygon."""
    out = []
    for i in range(len(points)):
        a, b = points[i], points[(i + 1) % len(points)]
        d = b - a
        n = np.array([d[1], -d[0]]) / math.hypot(d[0], d[1])
        out.append((a, b, n))
    return out


def convex_outside(x, y, piece: np.ndarray, eps: float):
    """*Symbolic*: ≥ 0 outside the convex anticlockwise piece (a smooth, conservative
    max of the edges' signed distances, m)."""
    value = None
    for a, _, n in edges(piece):
        d = n[0] * (x - a[0]) + n[1] * (y - a[1])
        value = d if value is None else smooth_max(value, d, eps)
    return value


def segment_distance(p: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """The distance of the points p (n × 2) from the segment ab."""
    d = b - a
    L2 = float(d @ d)
    s = np.clip(((p - a) @ d) / L2, 0.0, 1.0) if L2 > 0 else np.zeros(len(p))
    q = a + s[:, None] * d
    return np.hypot(p[:, 0] - q[:, 0], p[:, 1] - q[:, 1])


def inside_polygon(p: np.ndarray, points: np.ndarray) -> np.ndarray:
    """Whether each of the points p (n × 2) lies inside the polygon (crossing number)."""
    x, y = p[:, 0], p[:, 1]
    inside = np.zeros(len(p), bool)
    for i in range(len(points)):
        (x1, y1), (x2, y2) = points[i - 1], points[i]
        crosses = (y1 > y) != (y2 > y)
        with np.errstate(divide="ignore", invalid="ignore"):
            xc = x1 + (y - y1) * (x2 - x1) / (y2 - y1)
        inside ^= crosses & (x < xc)
    return inside


def polygon_clearance(p: np.ndarray, points: np.ndarray) -> np.ndarray:
    """The signed distance of the points p (n × 2) from the polygon's boundary: positive
    outside, negative inside."""
    d = np.min([segment_distance(p, points[i - 1], points[i]) for i in range(len(points))], 0)
    return np.where(inside_polygon(p, points), -d, d)


def gnomonic_basis(centre: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(c, e1, e2): the unit centre of a gnomonic projection and two unit vectors that
    span its tangent plane (east and north at c; at a pole, any)."""
    c = centre / np.linalg.norm(centre)
    e1 = np.cross([0.0, 0.0, 1.0], c)
    if np.linalg.norm(e1) < 1e-12:
        e1 = np.array([0.0, 1.0, 0.0])
    e1 /= np.linalg.norm(e1)
    return c, e1, np.cross(c, e1)


def gnomonic(s: np.ndarray, basis) -> np.ndarray:
    """The gnomonic projection (n × 2, in units of the sphere's radius) of unit vectors s
    (n × 3) in the front hemisphere of the basis's centre: great circles become lines."""
    c, e1, e2 = basis
    w = s @ c
    return np.stack([(s @ e1) / w, (s @ e2) / w], axis=1)


def from_gnomonic(q: np.ndarray, basis) -> np.ndarray:
    """The unit vectors (n × 3) that project to the points q (n × 2)."""
    c, e1, e2 = basis
    v = c[None, :] + q[:, :1] * e1[None, :] + q[:, 1:2] * e2[None, :]
    return v / np.linalg.norm(v, axis=1, keepdims=True)


def angle_between(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """The angles between the unit vectors a and b (… × 3), rad (atan2 form)."""
    cr = np.cross(a, b)
    return np.arctan2(np.linalg.norm(cr, axis=-1), np.sum(a * b, axis=-1))


def arc_distance(s: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """The angle of the unit vectors s (n × 3) from the minor great-circle arc ab, rad."""
    n = np.cross(a, b)
    n = n / np.linalg.norm(n)
    foot = s - (s @ n)[:, None] * n[None, :]
    within = (np.cross(a, foot) @ n >= 0) & (np.cross(foot, b) @ n >= 0)
    to_circle = np.arcsin(np.clip(np.abs(s @ n), 0.0, 1.0))
    ends = np.minimum(angle_between(s, a[None, :]), angle_between(s, b[None, :]))
    return np.where(within, to_circle, ends)
