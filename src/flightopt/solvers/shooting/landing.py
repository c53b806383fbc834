"""Soft landing by shooting on the switch time (any gravity, drag law and mass model).

For a trial switch time t* the flight is integrated (free fall, then full thrust) and
the residual is how far the burn misses a soft landing:

- the altitude where the burn brings the rocket to rest, if it stops above the ground;
- −v²/(2g) of the touchdown speed v, if it hits the ground still moving.

Both tend to 0 at a soft landing, so r(t*) is continuous, and it decreases with t*
(a later switch stops lower). The bracket comes from the physics, not from a guess:
r(0) ≥ 0 unless the rocket is already below the stopping curve (then no switch time
works: infeasible), and r < 0 at the moment the free fall reaches the ground. Brent's
method finds the unique root in between.
"""

from __future__ import annotations

import time

from scipy.optimize import brentq

from ...problems.landing import SoftLanding
from ...result import Result, Status
from . import landing_flight as flight

METHOD = "shooting"
XTOL = 1e-13


def applies(problem: SoftLanding) -> str | None:
    return None


def _fail(problem, status, message, start, **stats):
    stats["wall_time"] = time.perf_counter() - start
    return Result(problem.kind, METHOD, status, message, stats=stats)


def solve(problem: SoftLanding) -> Result:
    start = time.perf_counter()
    veh, env, init = problem.vehicle, problem.environment, problem.initial
    g0 = env.gravity
    if init.altitude == 0 and init.velocity == 0:
        return _fail(problem, Status.INFEASIBLE,
                     "already at rest on the ground (altitude 0, velocity 0): there is no descent",
                     start)
    if veh.constant_mass and veh.max_thrust <= veh.mass * g0:
        ratio = veh.max_thrust / (veh.mass * g0)
        return _fail(problem, Status.INFEASIBLE,
                     f"thrust-to-weight ratio {ratio:.3g} < 1: a constant-mass rocket cannot "
                     "stop; raise vehicle.max_mass_flow or vehicle.exhaust_velocity", start)

    nfev = 0

    def residual(t_switch: float) -> float:
        nonlocal nfev
        fall = flight.free_fall(problem, t_switch)
        end = flight.burn(problem, fall.t, fall.state)
        nfev += fall.nfev + end.nfev
        y, v = float(end.state[0]), float(end.state[1])
        if end.reason == "ground":
            return -v * v / (2 * g0)
        if end.reason == "stop" or v > 0:
            return y
        # Burnt its whole mass while still falling: the switch came too late.
        return -max(v * v / (2 * g0), 1e-300)

    ground = flight.free_fall(problem)
    if ground.reason != "ground":
        return _fail(problem, Status.INFEASIBLE,
                     "never falls back to the ground (initial velocity above escape speed)",
                     start)
    r0 = residual(0.0)
    if r0 < 0:
        speed = flight.immediate_burn_impact_speed(problem)
        return _fail(problem, Status.INFEASIBLE,
                     "already below the stopping curve at t = 0: start the burn immediately "
                     f"and it still reaches the ground at {speed:.3g} m/s", start, nfev=nfev)
    if r0 == 0:
        t_switch = 0.0
    else:
        r_ground = residual(ground.t)
        if not r_ground < 0:
            return _fail(problem, Status.SOLVER_FAILED,
                         f"could not bracket the switch time: a burn started at touchdown "
                         f"(t = {ground.t:.6g} s) leaves residual {r_ground:.3g} ≥ 0; the "
                         "scenario is probably degenerate (altitude or speeds near 0)",
                         start, nfev=nfev)
        t_switch, info = brentq(residual, 0.0, ground.t, xtol=XTOL, rtol=8.9e-16,
                                maxiter=200, full_output=True, disp=False)
        if not info.converged:
            return _fail(problem, Status.SOLVER_FAILED,
                         f"Brent's method did not converge on the switch time ({info.flag})",
                         start, nfev=nfev)
    fall = flight.free_fall(problem, t_switch)
    end = flight.burn(problem, fall.t, fall.state)
    if end.reason not in ("stop", "ground"):
        return _fail(problem, Status.SOLVER_FAILED,
                     f"the burn from t* = {t_switch:.6g} s ended by '{end.reason}', not at "
                     "touchdown; the shooting bracket was not valid", start, nfev=nfev)
    used = float(end.state[2])
    if used > veh.propellant:
        return _fail(problem, Status.INFEASIBLE,
                     f"needs {used:.4g} kg of propellant, has {veh.propellant:.4g} kg "
                     "(vehicle.mass − vehicle.dry_mass)", start, nfev=nfev)
    values = {
        "switch_time": float(t_switch),
        "final_time": end.t,
        "final_mass": veh.mass - used,
        "propellant_used": used,
        "burn_time": end.t - t_switch,
    }
    stats = {"wall_time": time.perf_counter() - start, "nfev": nfev}
    message = "shooting on the switch time (DOP853 with event detection, Brent)"
    return Result(problem.kind, METHOD, Status.UNVERIFIED, message, values, stats=stats)
