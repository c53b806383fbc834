"""Zermelo in the linear shear by the closed form: `solve` for one problem.

The vectorised solver is `zermelo_shear.minimum_time`; this wraps it in the common
`Result`, with the heading law tan β(t) = tan β_s + rate·t as the control to re-fly and
the analytic path as the trajectory.
"""

from __future__ import annotations

import math
import time
from typing import cast

import numpy as np

from ...models.wind import LinearShear
from ...problems.zermelo import Zermelo
from ...result import Result, Status, Trajectory
from . import zermelo_shear

METHOD = "closed-form"


def applies(problem: Zermelo) -> str | None:
    if problem.obstacles:
        return (
            "the problem has no-fly zones (obstacles), which the closed form ignores; "
            "method 'collocation' keeps out of them"
        )
    if isinstance(problem.wind, LinearShear):
        return None
    return f"the closed form covers the linear shear wind only, not {type(problem.wind).__name__}"


def solve(problem: Zermelo) -> Result:
    start = time.perf_counter()
    # `applies` admits the linear shear only.
    V, rate = problem.airspeed, cast(LinearShear, problem.wind).rate
    s, g = problem.start, problem.target
    out = zermelo_shear.minimum_time(s.x, s.y, g.x, g.y, V, rate)
    stats: dict[str, float] = {"extremals": int(out["n_extremals"])}
    if not bool(out["reachable"]):
        stats["wall_time"] = time.perf_counter() - start
        return Result(
            problem.kind,
            METHOD,
            Status.INFEASIBLE,
            "no extremal of the shear current reaches the target",
            stats=stats,
        )
    T = float(out["final_time"])
    beta_s, beta_e = float(out["initial_heading"]), float(out["final_heading"])
    law = zermelo_shear.heading_law(beta_s, rate)
    t = np.linspace(0.0, T, 400)
    x, y = zermelo_shear.path(s.x, s.y, beta_s, T, V, rate, t)
    values = {
        "final_time": T,
        "initial_heading_deg": math.degrees(beta_s) % 360.0,
        "final_heading_deg": math.degrees(beta_e) % 360.0,
    }
    stats["wall_time"] = time.perf_counter() - start
    trajectory = Trajectory(t=t, states={"x": x, "y": y}, controls={"heading": law(t)})
    message = (
        f"closed form in the linear shear ({stats['extremals']} extremal(s) through "
        "the target; the fastest)"
    )
    return Result(
        problem.kind,
        METHOD,
        Status.UNVERIFIED,
        message,
        values,
        trajectory=trajectory,
        stats=stats,
        control_laws={"heading": law},
    )
