"""Numerical flight of the vertical rocket, phase by phase, with event detection.

The state is (y, v, p): altitude (m), velocity (m/s, up positive), propellant burnt
(kg). The right-hand side is `SoftLanding.rhs`, the same physics the closed forms solve.
A burn may be limited to a floor mass (the dry mass); see `burn`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.integrate import solve_ivp

from ...problems.landing import SoftLanding

RTOL = 1e-12
ATOL = 1e-12
METHOD = "DOP853"
NEVER = 1e9
"""Upper end of a free-fall integration (s): a terminal event ends it long before."""


class IntegrationFailed(RuntimeError):
    """solve_ivp gave up (typically: the mass is burnt down to almost nothing)."""


@dataclass(frozen=True)
class PhaseEnd:
    """How a phase ended: ``"stop"`` (v back to 0 from below), ``"ground"`` (y = 0),
    ``"exhausted"`` (the whole initial mass burnt) or ``"time"`` (reached its end time)."""

    reason: str
    t: float
    state: np.ndarray
    nfev: int


def _rhs(problem: SoftLanding, mass_flow: float):
    def f(t, s):
        return problem.rhs(t, s, mass_flow)

    return f


def _ground(t, s):
    return s[0]


_ground.terminal = True
_ground.direction = -1


def _stop(t, s):
    return s[1]


_stop.terminal = True
_stop.direction = 1


def _run(problem, mass_flow, t0, state0, t_end, events) -> PhaseEnd:
    sol = solve_ivp(
        _rhs(problem, mass_flow),
        (t0, t_end),
        np.asarray(state0, float),
        method=METHOD,
        rtol=RTOL,
        atol=ATOL,
        events=[e for _, e in events],
    )
    if sol.status == -1:
        raise IntegrationFailed(f"the integration from t = {t0:.6g} s failed: {sol.message}")
    for (name, _), t_ev, y_ev in zip(events, sol.t_events, sol.y_events, strict=True):
        if len(t_ev):
            return PhaseEnd(name, float(t_ev[0]), y_ev[0], sol.nfev)
    return PhaseEnd("time", float(sol.t[-1]), sol.y[:, -1], sol.nfev)


def initial_state(problem: SoftLanding) -> np.ndarray:
    return np.array([problem.initial.altitude, problem.initial.velocity, 0.0])


def free_fall(problem: SoftLanding, t_end: float = NEVER) -> PhaseEnd:
    """Engine off from t = 0 until `t_end` or the ground, whichever comes first."""
    if t_end == 0:
        return PhaseEnd("time", 0.0, initial_state(problem), 0)
    return _run(problem, 0.0, 0.0, initial_state(problem), t_end, [("ground", _ground)])


def burn(problem: SoftLanding, t0: float, state0, floor_mass: float | None) -> PhaseEnd:
    """Full thrust from (t0, state0) until the rocket stops, lands, or burns out.

    The burn ends ("exhausted") when the mass m0 − p reaches `floor_mass` (the dry mass).
    `floor_mass=None` lifts the limit, to measure how much propellant a landing would
    need: with variable mass the burn may then go on until just short of zero mass;
    with constant mass (the mass does not enter the dynamics) it goes on until the
    rocket stops or lands, which happens within |v|/(a_T − g0) plus a margin (the caller
    has checked that a_T > g0).
    """
    veh = problem.vehicle
    state0 = np.asarray(state0, float)
    if state0[0] <= 0 and state0[1] < 0:
        return PhaseEnd("ground", t0, state0, 0)
    events = [("stop", _stop), ("ground", _ground)]
    if floor_mass is None and veh.constant_mass:
        brake = veh.max_thrust / veh.mass - problem.environment.gravity
        t_end = t0 + 2 * (abs(state0[1]) + 1.0) / brake + 1.0
    else:
        # Never burn quite to zero mass, where the acceleration αk/m diverges.
        floor = max(veh.mass * 1e-9, floor_mass or 0.0)
        remaining = veh.mass - floor - state0[2]

        def exhausted(t, s):
            return remaining - (s[2] - state0[2])

        exhausted.terminal = True
        events.append(("exhausted", exhausted))
        # A little beyond the burn-out, so that the event fires inside the interval.
        t_end = t0 + max(remaining, 0.0) / veh.max_mass_flow * (1 + 1e-6) + 1e-9
    return _run(problem, veh.max_mass_flow, t0, state0, t_end, events)


def immediate_burn_impact_speed(problem: SoftLanding) -> float:
    """Speed (m/s) at which a full burn from t = 0 meets the ground (0 if it stops first)."""
    end = burn(problem, 0.0, initial_state(problem), None)
    return abs(float(end.state[1])) if end.reason == "ground" else 0.0
