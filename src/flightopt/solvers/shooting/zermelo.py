"""Zermelo navigation by indirect shooting, for any smooth (possibly time-varying) wind.

An extremal is fixed by its initial heading β0: integrate (x, y, β) with the steering
equation (`Zermelo.extremal_rhs`). Rather than guessing (β0, T) and hoping Newton's
method converges (the seed's FindRoot), sample a fan of initial headings around the
circle and follow each extremal to its closest approaches to the target. The signed miss
at the k-th closest approach, m_k(β0) = (ṙ × (r − r_T))/|ṙ|, is continuous in β0 and
changes sign where an extremal passes through the target: every sign change between
neighbouring fan headings brackets a hitting extremal, which Brent's method refines in
β0 alone (T is the time of that closest approach). The fastest hit is the answer;
none within the time horizon means the target is not reached (infeasible).

Some fifty extremals are flown a solve, so they are flown by `dop853.integrate`:
`solve_ivp`'s DOP853, step for step, on plain floats, with the wind's velocity and
gradient from one fused evaluation (`zermelo_flight`), about five times faster than
`solve_ivp` on this three-state system.
"""

from __future__ import annotations

import math
import time

import numpy as np
from scipy.optimize import brentq

from ...errors import FlightoptError
from ...problems.zermelo import Zermelo
from ...result import Result, Status, Trajectory
from ._events import mark_event
from .dop853 import integrate
from .zermelo_geometry import geometry

METHOD = "shooting"
RTOL = 1e-12
ATOL = 1e-12
FAN = 36
"""Initial headings sampled around the circle (10° apart)."""
COARSE_RTOL = 1e-6
COARSE_XTOL = 1e-7
"""The fan and a first root per bracket are found at this tolerance and to this width in
the heading (rad): enough to tell the extremals apart and to rank them."""
FINE_XTOL = 1e-12
"""The final root in the heading (rad): the miss then moves by about 1e-12 of the
distance, far inside the 1e-9 the hit must meet."""
HORIZON = 10.0
"""The extremals are followed for HORIZON × the still-air time distance/airspeed."""
MAX_APPROACHES = 2
"""Closest approaches followed per extremal: the fastest path may reach the target on
an extremal's second approach (seen in the linear shear: following only the first
missed the minimum for 3 of 32 start/target pairs, tests/test_zermelo_agree.py)."""


def applies(problem: Zermelo) -> str | None:
    return None


class _Fan:
    """Extremals from the start, integrated at a given tolerance, counting evaluations."""

    def __init__(self, problem: Zermelo, horizon: float, rtol: float) -> None:
        self.problem, self.horizon, self.rtol = problem, horizon, rtol
        self.geometry = geometry(problem)
        self.rhs = self.geometry.rhs
        self._flights: list = []
        self._seen: dict[float, tuple[list, object]] = {}
        """misses and solution per heading: Brent's method ends on a heading it has
        flown, and the answer's heading law comes from that same flight."""
        closest, *domain = self.geometry.events
        approach = mark_event(
            lambda t, s, ds: closest(t, s, ds), terminal=MAX_APPROACHES, direction=1
        )
        self.events = [approach, *domain]

    def extremal(self, heading0: float, t_end: float | None = None, dense: bool = False):
        sol = integrate(
            self.rhs,
            (0.0, self.horizon if t_end is None else t_end),
            self.geometry.initial(heading0),
            rtol=self.rtol,
            atol=self.rtol,
            events=() if t_end is not None else self.events,
            dense_output=dense,
        )
        self._flights.append(sol)
        return sol

    @property
    def nfev(self) -> int:
        """Right-hand side evaluations so far, with those of dense outputs built since."""
        return sum(flight.nfev for flight in self._flights)

    def misses(self, heading0: float) -> list[tuple[float, float, float]]:
        """(signed miss, time, distance) at each closest approach, in order."""
        if heading0 in self._seen:
            return self._seen[heading0][0]
        try:
            sol = self.extremal(heading0, dense=self.rtol == RTOL)
        except FlightoptError:  # left the domain of the wind field
            self._seen[heading0] = ([], None)
            return []
        out = []
        for t, s in zip(
            sol.t_events[0][:MAX_APPROACHES], sol.y_events[0][:MAX_APPROACHES], strict=False
        ):
            miss = self.geometry.miss(t, s)
            if miss is not None:  # None: a standstill, not an approach
                out.append((miss[0], float(t), miss[1]))
        self._seen[heading0] = (out, sol)
        return out

    def flight(self, heading0: float):
        """The (dense) solution already flown from `heading0`, if any."""
        return self._seen.get(heading0, (None, None))[1]

    def root(self, a: float, b: float, k: int, xtol: float) -> float | None:
        """The heading in [a, b] whose k-th closest approach hits the target."""

        def miss(h):
            m = self.misses(h)
            return m[k][0] if len(m) > k else float("nan")

        try:
            return brentq(miss, a, b, xtol=xtol, rtol=8.9e-16, maxiter=100)
        except ValueError:  # no sign change, or the k-th approach vanished in between
            return None


def _brackets(fan: _Fan) -> list[tuple[float, float, int]]:
    """(a, b, k): neighbouring fan headings whose k-th signed misses differ in sign."""
    headings = np.linspace(0.0, 2 * math.pi, FAN, endpoint=False)
    samples = [fan.misses(h) for h in headings]
    out = []
    for i in range(FAN):
        a, b = headings[i], headings[(i + 1) % FAN] + (2 * math.pi if i == FAN - 1 else 0)
        ma, mb = samples[i], samples[(i + 1) % FAN]
        out += [(a, b, k) for k in range(min(len(ma), len(mb))) if ma[k][0] * mb[k][0] <= 0]
    return out


def _hits(problem: Zermelo, horizon: float, tol: float, refine_all: bool = False):
    """(T, β0, refined, flight) of the extremals through the target, the fastest ones
    refined to full precision (with their dense solution); and a function that counts
    the right-hand side evaluations (so far: a dense solution is built when first used).

    The fan and a first root per bracket use a loose tolerance (COARSE_RTOL, COARSE_XTOL);
    only candidates within 1e-5 of the fastest time are solved again at rtol 1e-12, from
    a narrow bracket around the coarse root.
    """
    coarse = _Fan(problem, horizon, COARSE_RTOL)
    candidates = []
    for a, b, k in _brackets(coarse):
        h = coarse.root(a, b, k, xtol=COARSE_XTOL)
        if h is None:
            continue
        m = coarse.misses(h)
        # A loose filter (the coarse flight is only good to ~1e-6 relative; spurious sign
        # changes, where the k-th approach jumps, miss by a good fraction of the
        # distance): the fine stage confirms every hit to `tol`.
        if len(m) > k and m[k][2] <= 1e-3 * max(problem.distance, 1.0):
            candidates.append((m[k][1], h, k))
    fine = _Fan(problem, horizon, RTOL)
    hits = []
    best = min((c[0] for c in candidates), default=math.inf)
    for T, h, k in sorted(candidates):
        if T > best * (1 + 1e-5) and not refine_all:
            hits.append((T, h % (2 * math.pi), False, None))
            continue
        for width in (1e-6, 1e-4, 1e-2):
            root = fine.root(h - width, h + width, k, xtol=FINE_XTOL)
            if root is not None:
                m = fine.misses(root)
                if len(m) > k and m[k][2] <= tol:
                    hits.append((m[k][1], root % (2 * math.pi), True, fine.flight(root)))
                break
    return hits, lambda: coarse.nfev + fine.nfev


def extremals(problem: Zermelo) -> list[tuple[float, float]]:
    """Every extremal through the target the fan finds, as (T, initial heading in rad),
    fastest first, each refined to full precision (for reports on local optima)."""
    horizon = HORIZON * problem.distance / problem.airspeed
    found, _ = _hits(problem, horizon, 1e-9 * max(problem.distance, 1.0), refine_all=True)
    return sorted((T, h) for T, h, refined, _ in found if refined)


def heading_law(problem: Zermelo, heading0: float, final_time: float):
    """β(t) along the extremal that sets out at `heading0`, for 0 ≤ t ≤ `final_time`."""
    horizon = HORIZON * problem.distance / problem.airspeed
    sol = _Fan(problem, horizon, RTOL).extremal(heading0, t_end=final_time, dense=True)
    return lambda t: sol.sol(t)[2]


def solve(problem: Zermelo) -> Result:
    start = time.perf_counter()
    d = problem.distance
    if d == 0:
        laws = {"heading": lambda t: 0.0 * np.asarray(t)}
        values = {"final_time": 0.0, "initial_heading_deg": 0.0, "final_heading_deg": 0.0}
        return Result(
            problem.kind,
            METHOD,
            Status.UNVERIFIED,
            "start is the target",
            values,
            control_laws=laws,
        )
    shape = geometry(problem)
    outside = shape.outside()
    if outside is not None:
        return Result(problem.kind, METHOD, Status.INFEASIBLE, outside, stats={})
    horizon = HORIZON * d / problem.airspeed
    found, nfev = _hits(problem, horizon, tol=1e-9 * max(d, 1.0))
    hits = [(T, h, sol) for T, h, refined, sol in found if refined]
    stats = {"nfev": nfev(), "extremals": len(found)}
    if not hits:
        stats["wall_time"] = time.perf_counter() - start
        return Result(
            problem.kind,
            METHOD,
            Status.INFEASIBLE,
            f"no extremal from the start reaches the target within {horizon:.4g} s "
            f"({HORIZON:g}× the still-air time): the wind forbids the crossing, or "
            "the target is out of the wind field's domain",
            stats=stats,
        )
    final_time, _, sol = min(hits, key=lambda hit: hit[0])
    t = np.linspace(0.0, final_time, 400)
    states = sol.sol(t)
    stats["nfev"] = nfev()  # now with the dense output just built
    values = {
        "final_time": float(final_time),
        "initial_heading_deg": shape.heading_deg(states[:, 0]),
        "final_heading_deg": shape.heading_deg(states[:, -1]),
    }
    stats["wall_time"] = time.perf_counter() - start
    path, controls = shape.trajectory(t, states)
    trajectory = Trajectory(t=t, states=path, controls=controls)
    return Result(
        problem.kind,
        METHOD,
        Status.UNVERIFIED,
        f"indirect shooting on the initial heading ({len(found)} extremal(s) "
        "through the target; the fastest)",
        values,
        trajectory=trajectory,
        stats=stats,
        control_laws={"heading": shape.heading_law(sol)},
    )
