"""No-fly zones: the fastest route that keeps out, on the plane and the sphere, against
exact shortest paths in still air; and the verification that refuses a route entering
a zone.

The exact values: a circle across the straight line gives the tangent–arc–tangent path
(tangents √(d² − ρ²) from each end plus the arc between the tangent points, the shorter
side); a cap on the sphere the same in spherical trigonometry (right spherical
triangles: cos d = cos t cos r, cos C = tan r / tan d; the small-circle arc R sin r ΔC);
a polygon the shortest path through its corners (Dijkstra on the visibility graph).
The method solves the chain of extremals and boundary arcs exactly: measured agreement
1e-12 relative (plane) and 6e-13 (sphere); the tests hold it to 1e-9.
"""

from __future__ import annotations

import heapq
import math

import numpy as np
import pytest

import flightopt
from flightopt import verification
from flightopt.result import Status

P = flightopt.Point
STILL = flightopt.wind.Uniform(0.0, 0.0)
RELATIVE = 1e-9


ORIGIN, TEN = P(0.0, 0.0), P(10.0, 0.0)


def _plane(*zones, wind=STILL, start=ORIGIN, target=TEN):
    return flightopt.Zermelo(
        airspeed=1.0, wind=wind, start=start, target=target, obstacles=tuple(zones)
    )


def _tangent_arc_tangent(a, b, c, rho) -> float:
    a, b, c = (np.asarray(v, float) for v in (a, b, c))
    da, db = np.linalg.norm(a - c), np.linalg.norm(b - c)
    phi = math.acos(float((a - c) @ (b - c)) / (da * db))
    turn = math.acos(rho / da) + math.acos(rho / db)
    arc = min(phi - turn, 2 * math.pi - phi - turn)
    assert arc > 0  # the circle does cross the straight line
    return math.sqrt(da**2 - rho**2) + math.sqrt(db**2 - rho**2) + rho * arc


def test_circle_across_the_line_gives_tangent_arc_tangent():
    problem = _plane(flightopt.Circle(P(5.0, 0.5), radius=2.0))
    result = flightopt.solve(problem, method="collocation")
    assert result.success, result.message
    exact = _tangent_arc_tangent((0, 0), (10, 0), (5, 0.5), 2.0)
    assert result["final_time"] == pytest.approx(exact, rel=RELATIVE)
    assert "round obstacles[0]" in result.message
    assert result.verification.errors["zone_entry"] == 0.0
    # the shorter side: below the centre
    assert np.min(result.trajectory.states["y"]) < -1.0
    assert result.trajectory.states.keys() == {"x", "y"}


def test_cap_on_the_sphere_gives_the_spherical_tangent_arc_tangent():
    A, B = flightopt.LatLon(45.0, 0.0), flightopt.LatLon(45.0, 20.0)
    m = np.add(A.unit_vector(), B.unit_vector())
    lat = math.degrees(math.atan2(m[2], math.hypot(m[0], m[1])))
    lon = math.degrees(math.atan2(m[1], m[0]))
    C = flightopt.LatLon(lat + 0.3, lon)  # just north of the great circle
    R, rho, V = 6_371_000.0, 200e3, 250.0
    problem = flightopt.ZermeloSphere(
        airspeed=V,
        wind=flightopt.wind.SolidBodyRotation(0.0),
        start=A,
        target=B,
        obstacles=(flightopt.Circle(C, radius=rho),),
    )
    result = flightopt.solve(problem, method="collocation")
    assert result.success, result.message

    a_, b_, c_ = (np.array(p.unit_vector()) for p in (A, B, C))

    def angle(u, v):
        return math.atan2(np.linalg.norm(np.cross(u, v)), u @ v)

    def across(u):  # the direction of u seen from the cap's centre
        w = u - (u @ c_) * c_
        return w / np.linalg.norm(w)

    r = rho / R
    da, db = angle(a_, c_), angle(b_, c_)
    tangents = math.acos(math.cos(da) / math.cos(r)) + math.acos(math.cos(db) / math.cos(r))
    turn = math.acos(math.tan(r) / math.tan(da)) + math.acos(math.tan(r) / math.tan(db))
    phi = math.acos(float(np.clip(across(a_) @ across(b_), -1.0, 1.0)))
    arc = min(phi - turn, 2 * math.pi - phi - turn)
    exact = R * (tangents + math.sin(r) * arc) / V
    assert exact > problem.great_circle_time
    assert result["final_time"] == pytest.approx(exact, rel=RELATIVE)
    assert result.trajectory.states.keys() == {"lat", "lon"}
    assert np.min(result.trajectory.states["lat"]) < lat  # the shorter side: south


def _depth(p, corners) -> np.ndarray:
    """How far inside the polygon the points p (n × 2) are (≤ 0 outside)."""
    inside, dist = np.zeros(len(p), bool), np.full(len(p), np.inf)
    x, y = p[:, 0], p[:, 1]
    for j in range(len(corners)):
        (x1, y1), (x2, y2) = corners[j - 1], corners[j]
        with np.errstate(divide="ignore", invalid="ignore"):
            inside ^= ((y1 > y) != (y2 > y)) & (x < x1 + (y - y1) * (x2 - x1) / (y2 - y1))
        a, b = np.array(corners[j - 1], float), np.array(corners[j], float)
        s = np.clip(((p - a) @ (b - a)) / float((b - a) @ (b - a)), 0.0, 1.0)
        dist = np.minimum(dist, np.linalg.norm(p - a - s[:, None] * (b - a), axis=1))
    return np.where(inside, dist, -dist)


def _visibility_shortest(start, target, corners) -> float:
    nodes = [np.array(start, float), np.array(target, float)]
    nodes += [np.array(c, float) for c in corners]

    def visible(a, b):
        s = np.linspace(0, 1, 2001)[1:-1, None]
        return bool(np.all(_depth(a + s * (b - a), corners) <= 1e-12))

    best = {0: 0.0}
    queue = [(0.0, 0)]
    while queue:
        d, i = heapq.heappop(queue)
        if i == 1:
            return d
        if d > best.get(i, math.inf):
            continue
        for j in range(len(nodes)):
            if j != i and visible(nodes[i], nodes[j]):
                dj = d + float(np.linalg.norm(nodes[j] - nodes[i]))
                if dj < best.get(j, math.inf):
                    best[j] = dj
                    heapq.heappush(queue, (dj, j))
    raise AssertionError("no path")


@pytest.mark.parametrize(
    "corners",
    [
        [(4, -1), (6, -1), (6, 1.5), (4, 1.5)],  # a square: rides its lower edge
        [(4, -1), (7, -1), (7, 0.5), (5, 0.5), (5, 2), (4, 2)],  # an L
        [(3, -1.5), (7, -1.5), (7, 1), (6, 1), (6, -0.5), (4, -0.5), (4, 1), (3, 1)],  # a U
    ],
    ids=["square", "L", "U"],
)
def test_polygon_across_the_line_gives_the_visibility_graph_path(corners):
    problem = _plane(flightopt.Polygon(tuple(P(*c) for c in corners)))
    result = flightopt.solve(problem, method="collocation")
    assert result.success, result.message
    exact = _visibility_shortest((0, 0), (10, 0), corners)
    assert result["final_time"] == pytest.approx(exact, rel=RELATIVE)
    assert "corner" in result.message


def test_a_zone_off_the_route_leaves_the_obstacle_free_answer():
    problem = _plane(flightopt.Circle(P(5.0, 3.0), radius=1.0))
    result = flightopt.solve(problem, method="collocation")
    assert result.success, result.message
    assert result.method == "shooting"
    assert result["final_time"] == pytest.approx(10.0, rel=1e-12)
    assert "keeps out of every zone" in result.message


def test_a_route_in_wind_keeps_out_and_is_slower_than_the_free_one():
    wind = flightopt.wind.Uniform(0.3, 0.2)
    zones = (
        flightopt.Circle(P(5.0, 0.5), radius=2.0),
        flightopt.Polygon((P(7, -1), P(8, -1), P(8, 1), P(7, 1))),
    )
    result = flightopt.solve(_plane(*zones, wind=wind), method="collocation")
    assert result.success, result.message
    free = flightopt.solve(_plane(wind=wind), method="shooting")
    assert result["final_time"] > free["final_time"]
    # the chain is no slower than the collocation it was read from, beyond that one's error
    assert result["final_time"] <= result.stats["collocation_final_time"] * (1 + 1e-3)


def test_a_closed_form_answer_through_a_zone_fails_verification():
    shear = flightopt.wind.LinearShear(rate=1.0)
    start, target = P(3.5, -1.8), P(0.0, 0.0)
    free = flightopt.solve(_plane(wind=shear, start=start, target=target))
    assert free.method == "closed-form" and free.success
    k = len(free.trajectory.t) // 2  # a zone round the middle of the free path
    centre = P(free.trajectory.states["x"][k], free.trajectory.states["y"][k])
    problem = _plane(flightopt.Circle(centre, radius=0.2), wind=shear, start=start, target=target)
    check = verification.verify(problem, free)
    assert not check.passed
    assert "enters obstacles[0] (a circle)" in check.message
    assert check.errors["zone_entry"] == pytest.approx(0.2, rel=1e-3)


def test_a_shooting_answer_through_a_cap_fails_verification():
    A, B = flightopt.LatLon(45.0, 0.0), flightopt.LatLon(45.0, 20.0)
    free_problem = flightopt.ZermeloSphere(
        airspeed=250.0, wind=flightopt.wind.SolidBodyRotation(0.0), start=A, target=B
    )
    free = flightopt.solve(free_problem, method="shooting")
    middle = free.trajectory.states
    k = len(middle["lat"]) // 2
    cap = flightopt.Circle(flightopt.LatLon(middle["lat"][k], middle["lon"][k]), radius=50e3)
    blocked = flightopt.ZermeloSphere(
        airspeed=250.0,
        wind=flightopt.wind.SolidBodyRotation(0.0),
        start=A,
        target=B,
        obstacles=(cap,),
    )
    check = verification.verify(blocked, free)
    assert not check.passed
    assert "obstacles[0] (a circle)" in check.message and "°" in check.message


def test_a_thin_corner_between_samples_is_not_skipped():
    # a spike 1e-4 wide, poking across the straight line: no sample need fall in it
    spike = flightopt.Polygon((P(5.0, 1.0), P(5.00005, -0.5), P(5.0001, 1.0)))
    problem = _plane(spike)
    free = flightopt.solve(_plane(), method="shooting")
    check = verification.verify(problem, free)
    assert not check.passed
    assert "enters obstacles[0] (a polygon)" in check.message


@pytest.mark.parametrize("end", ["start", "target"])
def test_a_start_or_target_inside_a_zone_is_infeasible(end):
    centre = P(0.0, 0.3) if end == "start" else P(10.0, -0.3)
    result = flightopt.solve(_plane(flightopt.Circle(centre, radius=1.0)), method="collocation")
    assert result.status is Status.INFEASIBLE
    assert f"the {end}" in result.message and "inside obstacles[0]" in result.message
