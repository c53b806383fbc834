"""Independent re-simulation of a Zermelo answer on the sphere.

The heading law ψ(t) (`Result.control_laws["heading"]`, rad from north, clockwise) is
flown with `solve_ivp` from the start for the claimed final time, through the position
equations only, in Cartesian form (the unit position s; ṡ = (V d(ψ) + w)/R with d =
sin ψ e + cos ψ n along the local east e and north n): the steering law the solver
integrated plays no part. The great-circle distance from the end to the target must be
within 1e-8 of the route's length (at least 1 m), and the flown route must keep out of
every no-fly zone (`obstacles.entered`). A route that needs the wind after the
forecast's last valid time, or outside its area, fails.
"""

from __future__ import annotations

import math

import numpy as np

from ..problems.zermelo_sphere import ZermeloSphere
from ..result import Result, Trajectory, Verification
from ._flight import Arc, FlightFailed, fly
from .zermelo import ATOL, METHOD, RTOL, claimed_time, tolerances, verdict


def _east_north(s):
    c = math.hypot(s[0], s[1])
    if c == 0:  # at a pole: east along +y, north = s × east
        return (0.0, 1.0, 0.0), (-s[2], 0.0, 0.0)
    return (-s[1] / c, s[0] / c, 0.0), (-s[2] * s[0] / c, -s[2] * s[1] / c, c)


def _lat_lon(s) -> tuple[float, float]:
    return math.atan2(s[2], math.hypot(s[0], s[1])), math.atan2(s[1], s[0])


def verify(problem: ZermeloSphere, result: Result) -> Verification:
    T = result.quantities["final_time"]
    heading = result.control_laws["heading"]
    tol = tolerances(problem)
    early = claimed_time(problem, T, tol)
    if early is not None:
        return early
    time_range = getattr(problem.wind, "time_range", None)
    if time_range is not None and T > time_range[1]:
        return Verification(
            False,
            {"miss_distance": math.nan},
            tol,
            f"the route takes {T:.6g} s, past the forecast's last valid time "
            f"({time_range[1]:.6g} s after the start): the wind after it is unknown; use "
            "a longer forecast or an earlier start",
        )
    V, R = problem.airspeed, problem.radius
    wind = problem.wind

    def rhs(t, s):
        (ex, ey, ez), (nx, ny, nz) = _east_north(s)
        lat, lon = _lat_lon(s)
        u, v = wind.velocity(lat, lon, t)
        psi = float(heading(t))
        a, b = V * math.sin(psi) + u, V * math.cos(psi) + v
        return [(a * ex + b * nx) / R, (a * ey + b * ny) / R, (a * ez + b * nz) / R]

    try:
        flight = fly(
            [Arc("flight", rhs, (0.0, T))],
            list(problem.start.unit_vector()),
            method=METHOD,
            rtol=RTOL,
            atol=ATOL,
        )
    except FlightFailed as failure:
        return failure.verification(tol, f"solve_ivp {METHOD}")
    s = np.asarray(flight.final, dtype=float)
    target = np.asarray(problem.target.unit_vector())
    miss = R * math.atan2(float(np.linalg.norm(np.cross(s, target))), float(s @ target))
    t = np.linspace(0.0, T, 400)
    sx, sy, sz = flight.arcs[0].at(t)
    lat = np.degrees(np.arctan2(sz, np.hypot(sx, sy)))
    lon = np.degrees(np.arctan2(sy, sx))
    contains = getattr(wind, "contains", None)
    if contains is not None:
        outside = [i for i in range(len(t)) if not contains(*np.radians([lat[i], lon[i]]))]
        if outside:
            i = outside[0]
            return Verification(
                False,
                {"miss_distance": miss},
                tol,
                f"the route leaves the forecast's area at t = {t[i]:.6g} s "
                f"({lat[i]:.4g}°, {lon[i]:.4g}°): use a forecast that covers it",
            )
    trajectory = Trajectory(
        t=t,
        states={"lat": lat, "lon": lon},
        controls={"heading": np.array([float(heading(s)) for s in t])},
    )
    return verdict(problem, flight, T, miss, tol, trajectory, noun="route", unit=" m")
