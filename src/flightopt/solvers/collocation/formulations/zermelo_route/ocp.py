"""The route round the zones as an optimal-control problem, and its first guess.

One phase, final time free, the heading the control (on the plane β from +x, on the
sphere ψ from north, clockwise):

- plane: states x, y (m), ẋ = V cos β + u, ẏ = V sin β + v;
- sphere: states lat, lon (rad), φ̇ = (V cos ψ + v)/R, λ̇ = (V sin ψ + u)/(R cos φ).

Each zone is a path constraint, held at the collocation points:

- a circle: |r − c|²/ρ² ≥ 1 on the plane; on the sphere (cos(ρ/R) − s·c)/(1 − cos(ρ/R))
  ≥ 0, the cap in its dot-product form;
- a polygon: the union of the triangles of an ear-clipping triangulation (on the sphere
  in the gnomonic projection from the polygon's centre, where great circles are lines),
  each kept out by `models.zones.smooth_max` of its edges' signed distances (on the
  sphere R n·s, n an edge's outward pole), with ε = 2 % of the zone's size: ≤ the exact
  maximum (conservative) and equal to it on the edges away from the corners, so the
  route keeps out of a rounding of at most 0.15 ε round each corner. The polish
  (`polish`) then replaces the route by the exact one through the corners.
"""

from __future__ import annotations

import math

import numpy as np

from .....models import zones as Z
from .....problems.ocp import Constraint, OptimalControlProblem, Phase
from .frame import PlaneFrame

SMOOTHING = 0.02
"""ε of a polygon's smooth maximum, as a share of the zone's size."""


def build(problem, fr: PlaneFrame, P: np.ndarray, duration: float) -> OptimalControlProblem:
    """The optimal-control problem, its guess the route through the positions P (n ×
    dim, from the start to the target) flown in `duration`."""
    tau = _arc_parameter(fr, P)
    if fr.sphere:
        named = fr.named(P)
        lat = np.radians(named["lat"])
        lon = np.unwrap(np.radians(named["lon"]))
        states = {"lat": lat, "lon": lon}
        heading = np.unwrap(np.arctan2(np.gradient(lon) * np.cos(lat), np.gradient(lat)))
    else:
        states = {"x": P[:, 0], "y": P[:, 1]}
        heading = np.unwrap(np.arctan2(np.gradient(P[:, 1]), np.gradient(P[:, 0])))
    guess: dict[str, object] = {name: _interpolant(tau, values) for name, values in states.items()}
    guess["heading"] = _interpolant(tau, heading)
    guess["duration"] = duration
    names = list(states)
    first, last = (
        {n: float(v[0]) for n, v in states.items()},
        {n: float(v[-1]) for n, v in states.items()},
    )
    if fr.sphere:
        bounds = {"lat": (-0.5 * math.pi, 0.5 * math.pi), "lon": None}
        scale = {"lat": 1.0, "lon": 1.0, "heading": math.pi, "duration": duration}
        dynamics = _sphere_dynamics(problem)
        path = tuple(c for zone in fr.zones for c in _sphere_constraints(fr, zone))
    else:
        bounds = dict.fromkeys(names)
        L = fr.length
        scale = {"x": L, "y": L, "heading": math.pi, "duration": duration}
        dynamics = _plane_dynamics(problem)
        path = tuple(c for zone in fr.zones for c in _plane_constraints(zone))
    route = Phase(
        "route",
        states=bounds,
        controls={"heading": None},
        dynamics=dynamics,
        duration=(0.0, math.inf),
        initial=first,
        final=last,
        path=path,
        scale=scale,
        guess=guess,
    )
    return OptimalControlProblem(
        (route,),
        objective=lambda e: e.final_time,
        name="Zermelo route round no-fly zones",
        objective_scale=duration,
    )


def _arc_parameter(fr, P) -> np.ndarray:
    steps = np.array([fr.path_length(P[k : k + 2]) for k in range(len(P) - 1)])
    s = np.concatenate([[0.0], np.cumsum(steps)])
    return s / s[-1] if s[-1] > 0 else np.linspace(0.0, 1.0, len(P))


def _interpolant(tau, values):
    tau, values = np.asarray(tau, float), np.asarray(values, float)
    return lambda t: np.interp(t, tau, values)


def _plane_dynamics(problem):
    def dynamics(x, u, p, t):
        dx, dy = problem.rhs(t, x["x"], x["y"], u["heading"])
        return {"x": dx, "y": dy}

    return dynamics


def _sphere_dynamics(problem):
    V, R, wind = problem.airspeed, problem.radius, problem.wind

    def dynamics(x, u, p, t):
        lat, lon, psi = x["lat"], x["lon"], u["heading"]
        east, north = wind.velocity(lat, lon, t)
        return {
            "lat": (V * np.cos(psi) + north) / R,
            "lon": (V * np.sin(psi) + east) / (R * np.cos(lat)),
        }

    return dynamics


def _plane_constraints(zone) -> list[Constraint]:
    name = f"obstacles[{zone.index}]"
    if zone.kind == "circle":
        (cx, cy), r2 = zone.centre, zone.radius**2

        def disc(x, u, p, t, cx=cx, cy=cy, r2=r2):
            return ((x["x"] - cx) ** 2 + (x["y"] - cy) ** 2) / r2

        return [Constraint(f"{name} (outside the circle)", disc, lower=1.0)]
    out = []
    for k, piece in enumerate(zone.pieces):
        size = float(np.max(np.ptp(piece, axis=0)))
        eps = SMOOTHING * size

        def outside(x, u, p, t, piece=piece, eps=eps, size=size):
            return Z.convex_outside(x["x"], x["y"], piece, eps) / size

        out.append(Constraint(f"{name} (outside piece {k})", outside, lower=0.0))
    return out


def _sphere_constraints(fr, zone) -> list[Constraint]:
    name = f"obstacles[{zone.index}]"
    R = fr.R
    if zone.kind == "circle":
        c = zone.centre
        cos_r = math.cos(zone.radius / R)
        depth = 1.0 - cos_r

        def cap(x, u, p, t, c=c, cos_r=cos_r, depth=depth):
            sx, sy, sz = Z.unit_vector(x["lat"], x["lon"])
            return (cos_r - (c[0] * sx + c[1] * sy + c[2] * sz)) / depth

        return [Constraint(f"{name} (outside the cap)", cap, lower=0.0)]
    out = []
    for k, piece in enumerate(zone.pieces):
        corners = Z.from_gnomonic(piece, zone.basis)
        middle = corners.sum(axis=0)
        poles = []
        for j in range(len(corners)):
            n = np.cross(corners[j], corners[(j + 1) % len(corners)])
            n /= np.linalg.norm(n)
            poles.append(-n if n @ middle > 0 else n)
        size = R * float(np.max(Z.angle_between(corners[:, None, :], corners[None, :, :])))
        eps = SMOOTHING * size

        def outside(x, u, p, t, poles=poles, eps=eps, size=size):
            sx, sy, sz = Z.unit_vector(x["lat"], x["lon"])
            value = None
            for n in poles:
                d = R * (n[0] * sx + n[1] * sy + n[2] * sz)
                value = d if value is None else Z.smooth_max(value, d, eps)
            return value / size

        out.append(Constraint(f"{name} (outside piece {k})", outside, lower=0.0))
    return out
