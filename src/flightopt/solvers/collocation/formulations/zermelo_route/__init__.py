"""The fastest Zermelo route that keeps out of no-fly zones, on the plane or the sphere.

1. The start and the target must lie outside every zone (else: INFEASIBLE, naming the
   zone).
2. The obstacle-free answer (the shooting's fastest extremal) is flown; when it keeps
   out of every zone, by more than its sampling could miss, it is the answer.
3. Otherwise a collocation (`ocp`: the zones as path constraints) starts from that
   extremal pushed out of the zones, and finds which boundaries the fastest route runs
   along and which corners it turns round, and when.
4. `polish` solves that chain of extremals and boundary arcs exactly (to the
   integration's 1e-12); its heading law is the answer's, re-flown by the
   verification, which checks that the route never enters a zone. When the chain
   cannot be solved, or leaves the zones' boundaries, the collocation's own heading is
   returned and the message says so.

The answer is a local optimum: the collocation keeps each zone on the side of it the
free extremal passes (the side the push sends the guess to).
"""

from __future__ import annotations

import dataclasses
import math
import time

import numpy as np

from .....result import Result, Status, Trajectory
from ... import check_options, failure_result, solve_problem
from . import ocp, polish
from .frame import PlaneFrame, RideFailed, frame

DEFAULT_INTERVALS = 60
PUSH_SHARE = 0.05
"""The guess is pushed this share of each zone's size out of it."""
CLEAR_SHARE = 1e-6
"""A route that keeps this share of the length scale (plus its sampling step) out of
every zone needs no collocation."""
RETRY_MAX_INTERVALS = 400
"""The mesh limit of the adaptive solve that follows a chain that did not come out."""
ACCEPT = 1e-9
"""The polished chain must meet its junctions and the target to this share of the
length scale."""


def applies(problem) -> str | None:
    if not problem.obstacles:
        return "the problem has no no-fly zones (obstacles): use method 'shooting'"
    if getattr(problem.wind, "bounds", None) is not None:
        return "a gridded wind cannot be written as a collocation's symbolic dynamics"
    return None


def solve(problem, transcription: str, options: dict) -> Result:
    started = time.perf_counter()
    check_options(options)
    fr = frame(problem)
    inside = _start_or_target_inside(fr)
    if inside is not None:
        return Result(problem.kind, transcription, Status.INFEASIBLE, inside)
    free = _free_answer(problem)
    P, T = _free_route(fr, free)
    if free is not None and free.status is Status.UNVERIFIED and _keeps_out(fr, P):
        return dataclasses.replace(
            free,
            message=f"{free.message}; the obstacle-free route keeps out of every zone",
            stats={**free.stats, "wall_time": time.perf_counter() - started},
        )
    for zone in fr.zones:
        P = fr.push(zone, P, PUSH_SHARE * zone.size)
    if free is not None and free.trajectory is not None:
        T *= fr.path_length(P) / max(fr.path_length(_free_route(fr, free)[0]), 1e-300)
    problem_ocp = ocp.build(problem, fr, P, T)
    opts = {"intervals": DEFAULT_INTERVALS, "mesh": "fixed", **options}
    out = solve_problem(problem_ocp, transcription, **opts)
    if out.failure is not None:
        return failure_result(problem.kind, transcription, out.failure)
    sol = out.solution
    assert sol is not None
    chain, worst, stats = _chain(fr, sol)
    if worst > ACCEPT * fr.length and "mesh" not in options and "guess" not in options:
        # the first mesh may have hidden an arc: refine it and read the chain again
        again = solve_problem(
            problem_ocp,
            transcription,
            **{"max_intervals": RETRY_MAX_INTERVALS, **opts, "mesh": "adaptive", "guess": sol},
        )
        if again.solution is not None:
            sol = again.solution
            chain, worst, stats = _chain(fr, sol)
    message = f"collocation ({transcription}, IPOPT {sol.ipopt_status}) round the zones: "
    message += chain.description if chain is not None else "no chain"
    if chain is not None and worst <= ACCEPT * fr.length:
        law, where = polish.laws(fr, chain)
        final = polish.final_time(chain)
        stats.update(polish_residual=worst, wall_time=time.perf_counter() - started)
        return _result(
            problem,
            fr,
            transcription,
            final,
            law,
            where,
            message + f"; the chain of extremals and boundary arcs solved exactly "
            f"(junction residual {worst:.2g} m; the collocation's time was "
            f"{sol.final_time:.10g} s)",
            stats,
        )
    # The chain did not come out: return the collocation's heading (its verification
    # holds it to the same bar, which a discretised route seldom meets).
    phase = sol.phases[0]

    def heading_law(tt):
        return (
            np.asarray(phase.control(tt))[..., 0]
            if np.ndim(tt)
            else float(phase.control_at(float(tt))[0])
        )

    def collocated_at(tt):
        return _collocated(fr, _states_at(phase, tt))

    stats["wall_time"] = time.perf_counter() - started
    return _result(
        problem,
        fr,
        transcription,
        sol.final_time,
        heading_law,
        collocated_at,
        message + f"; the exact chain could not be solved (residual {worst:.3g} m): the "
        "collocation's own heading",
        stats,
    )


def _chain(fr: PlaneFrame, sol) -> tuple[polish.Chain | None, float, dict]:
    """The exact chain of the collocation's structure, its largest residual (m; inf when
    it could not be flown) and the stats."""
    ts, xs, us, _ = sol.sample(1000)
    t, states, heading = ts[0], xs[0], us[0]["heading"]
    chain: polish.Chain | None = polish.structure(fr, t, _collocated(fr, states), heading)
    stats: dict = {
        "collocation_final_time": sol.final_time,
        "collocation_iterations": sol.iterations,
        "collocation_intervals": sum(ph.scheme.intervals for ph in sol.phases),
    }
    assert chain is not None
    try:
        chain, worst = polish.polish(fr, chain)
    except (RideFailed, ArithmeticError, ValueError) as error:
        chain, worst = None, math.inf
        stats["polish_error"] = str(error)
    return chain, worst, stats


def _states_at(phase, t):
    X = np.atleast_2d(phase.state(np.atleast_1d(t)))
    return {n: X[:, i] for i, n in enumerate(phase.states)}


def _collocated(fr: PlaneFrame, states: dict) -> np.ndarray:
    if fr.sphere:
        return fr.positions({k: np.degrees(states[k]) for k in ("lat", "lon")})
    return fr.positions(states)


def _result(problem, fr, method, final, law, where, message, stats) -> Result:
    t = np.linspace(0.0, final, 400)
    P = where(t)
    heading = law(t)
    values = {
        "final_time": float(final),
        "initial_heading_deg": fr.heading_deg(float(law(0.0))),
        "final_heading_deg": fr.heading_deg(float(law(final))),
    }
    trajectory = Trajectory(t=t, states=fr.named(P), controls={"heading": np.asarray(heading)})
    return Result(
        problem.kind,
        method,
        Status.UNVERIFIED,
        message,
        values,
        trajectory=trajectory,
        stats=stats,
        control_laws={"heading": law},
    )


def _start_or_target_inside(fr: PlaneFrame) -> str | None:
    tol = 1e-9 * fr.length
    for name, place, p in (
        ("start", fr.problem.start, fr.start),
        ("target", fr.problem.target, fr.target),
    ):
        for zone in fr.zones:
            depth = -float(fr.clearance(zone, p[None, :])[0])
            if depth > tol:
                return (
                    f"the {name} {place} lies inside obstacles[{zone.index}] ({depth:.4g} m "
                    "from its boundary): a route cannot "
                    + ("start" if name == "start" else "end")
                    + " in a no-fly zone; move it out of the zone"
                )
    return None


def _free_answer(problem) -> Result | None:
    from ....shooting import zermelo as shooting

    try:
        return shooting.solve(dataclasses.replace(problem, obstacles=()))
    except Exception:  # the guess may come from anywhere: a failed shooting is no answer
        return None


def _free_route(fr: PlaneFrame, free: Result | None) -> tuple[np.ndarray, float]:
    """The obstacle-free route's positions and time, or the straight (great-circle) line
    at the airspeed."""
    if free is not None and free.status is Status.UNVERIFIED and free.trajectory is not None:
        P = fr.positions(free.trajectory.states)
        return P, float(free.quantities["final_time"])
    s = np.linspace(0.0, 1.0, 200)[:, None]
    if fr.sphere:
        omega = math.acos(min(1.0, float(fr.start @ fr.target)))
        if omega < 1e-12:
            P = np.repeat(fr.start[None, :], len(s), axis=0)
        else:
            P = (np.sin((1 - s) * omega) * fr.start + np.sin(s * omega) * fr.target) / math.sin(
                omega
            )
    else:
        P = (1 - s) * fr.start + s * fr.target
    return P, fr.path_length(P) / fr.V


def _keeps_out(fr: PlaneFrame, P: np.ndarray) -> bool:
    """Whether the sampled route keeps out of every zone by more than the length of the
    step to its neighbours (so that nothing between the samples can reach a zone)."""
    steps = np.array([fr.path_length(P[k : k + 2]) for k in range(len(P) - 1)])
    reach = np.maximum(np.r_[steps, 0.0], np.r_[0.0, steps])
    need = reach + CLEAR_SHARE * fr.length
    return all(bool(np.all(fr.clearance(zone, P) > need)) for zone in fr.zones)
