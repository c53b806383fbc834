"""Independent re-simulation of a Zermelo answer.

The solution's heading law β(t) (`Result.control_laws["heading"]`) is flown through the
wind with `solve_ivp` (`_flight.fly`) from the start for the claimed final time; the miss
distance to the target must be within 1e-8 of the problem's length scale, and the
flown path must keep out of every no-fly zone (`obstacles.entered`). Only position
is integrated here: the steering equation the solvers used plays no part. A flight that
cannot be integrated (solve_ivp gives up, the path leaves a gridded wind) fails.
"""

from __future__ import annotations

import math

import numpy as np

from ..problems.zermelo import Zermelo
from ..result import Result, Trajectory, Verification
from ._flight import Arc, FlightFailed, fly
from .obstacles import check_zones

RTOL = 1e-12
ATOL = 1e-12
METHOD = "DOP853"
RELATIVE_TOLERANCE = 1e-8


def verify(problem: Zermelo, result: Result) -> Verification:
    T = result.quantities["final_time"]
    heading = result.control_laws["heading"]
    tol = tolerances(problem)
    early = claimed_time(problem, T, tol)
    if early is not None:
        return early
    p0 = [problem.start.x, problem.start.y]

    def rhs(t, s):
        return problem.rhs(t, s[0], s[1], float(heading(t)))

    try:  # fails e.g. where the path leaves a gridded wind field
        flight = fly([Arc("flight", rhs, (0.0, T))], p0, method=METHOD, rtol=RTOL, atol=ATOL)
    except FlightFailed as failure:
        return failure.verification(tol, f"solve_ivp {METHOD}")
    x, y = flight.final
    miss = math.hypot(x - problem.target.x, y - problem.target.y)
    t = np.linspace(0.0, T, 400)
    xs, ys = flight.arcs[0].at(t)
    trajectory = Trajectory(
        t=t,
        states={"x": xs, "y": ys},
        controls={"heading": np.array([float(heading(s)) for s in t])},
    )
    return verdict(problem, flight, T, miss, tol, trajectory)


def tolerances(problem) -> dict[str, float]:
    """The miss allowed: RELATIVE_TOLERANCE of the length scale (at least 1 m)."""
    return {"miss_distance": RELATIVE_TOLERANCE * max(problem.distance, 1.0)}


def claimed_time(problem, T: float, tol: dict[str, float]) -> Verification | None:
    """The verdict on a final time that needs no flight (not admissible, or 0), or None."""
    if not (T >= 0 and math.isfinite(T)):
        return Verification(False, {"miss_distance": math.nan}, tol, f"inadmissible T = {T}")
    if T == 0:
        miss = problem.distance
        return Verification(
            miss <= tol["miss_distance"], {"miss_distance": miss}, tol, "start is the target"
        )
    return None


def verdict(
    problem, flight, T: float, miss: float, tol, trajectory: Trajectory, noun="path", unit=""
) -> Verification:
    """The verdict on a flown route: its miss against the tolerance, and the no-fly zones
    (`check_zones`); `noun` and `unit` word the message ("route", " m" on the sphere)."""
    errors = {"miss_distance": miss}
    passed = miss <= tol["miss_distance"]
    message = (
        f"re-simulated {noun} ends {miss:.2g}{unit} from the target"
        if passed
        else f"re-simulation of the heading misses the target by {miss:.3g}{unit} > "
        f"{tol['miss_distance']:.3g}{unit}"
    )
    entry = check_zones(problem, flight.arcs[0], T, errors, tol)
    if entry is not None:
        passed, message = False, entry if passed else f"{message}; {entry}"
    return Verification(passed, errors, tol, message, f"solve_ivp {METHOD}", trajectory)
