"""Soft landing by the closed forms: a NumPy batch solver and the `solve` for one problem.

Which formula applies (MODELS.md §2): constant mass without drag
(`landing_constant_mass`), variable mass without drag (`landing_variable_mass`), constant
mass with R·v² drag (`landing_drag`). Gravity must be constant and the drag independent
of altitude; anything else is for the shooting method.
"""

from __future__ import annotations

import time

import numpy as np

from ...problems.landing import SoftLanding
from ...result import Result, Status
from .. import _landing_messages as messages
from . import _landing_codes as codes
from . import landing_constant_mass, landing_drag, landing_variable_mass

METHOD = "closed-form"


def solve_batch(
    *,
    altitude,
    velocity,
    mass,
    exhaust_velocity,
    max_mass_flow,
    gravity=9.81,
    drag_coefficient=0.0,
    dry_mass=0.0,
    constant_mass: bool = False,
) -> dict[str, np.ndarray]:
    """Solve many soft landings at once; the arguments broadcast like NumPy arrays.

    Returns arrays ``switch_time``, ``final_time``, ``final_mass``, ``propellant_used``
    (s, kg) and ``code`` (see `_landing_codes`; 0 = admissible). Entries whose code is not
    0 hold NaN or values of no physical meaning. `constant_mass` is one flag for the
    whole batch; variable-mass entries with drag have no closed form (code 4).
    """
    arrays = np.broadcast_arrays(
        *map(
            np.asarray,
            (
                altitude,
                velocity,
                mass,
                exhaust_velocity,
                max_mass_flow,
                gravity,
                drag_coefficient,
                dry_mass,
            ),
        )
    )
    H, V, m0, k, alpha, g, R, dry = (a.astype(float) for a in arrays)
    a_thrust = alpha * k / m0
    has_drag = R > 0
    if constant_mass:
        t_s, t_f, code = landing_constant_mass.switch_and_landing(H, V, g, a_thrust)
        if np.any(has_drag):
            d_s, d_f, d_code = landing_drag.switch_and_landing(
                H, V, g, a_thrust, np.sqrt(np.where(has_drag, R, 1.0) / m0)
            )
            t_s, t_f = np.where(has_drag, d_s, t_s), np.where(has_drag, d_f, t_f)
            code = np.where(has_drag, d_code, code)
        used = alpha * (t_f - t_s)
        m_f = m0 - used
    else:
        t_s, t_f, m_f, code = landing_variable_mass.switch_and_landing(H, V, g, m0, k, alpha)
        used = m0 - m_f
        code = np.where(has_drag, codes.NO_CLOSED_FORM, code)
    code = np.where((code == codes.OK) & (used > m0 - dry), codes.NO_PROPELLANT, code)
    return {
        "switch_time": t_s,
        "final_time": t_f,
        "final_mass": m_f,
        "propellant_used": used,
        "code": code.astype(np.int8),
    }


def applies(problem: SoftLanding) -> str | None:
    """None if the closed form covers `problem`, else the reason it does not."""
    if problem.variant is not None:
        return None
    env = problem.environment
    if env.gravity_model != "constant":
        return "inverse-square gravity has no closed form"
    if env.drag_decay > 0:
        return "altitude-dependent drag (drag_decay > 0) has no closed form"
    return "variable mass with drag has no closed form"


def infeasibility_reason(problem: SoftLanding, code: int, propellant_needed: float) -> str:
    """The physical reason, in words a user can act on, for a non-zero outcome code."""
    if code == codes.LOW_THRUST:
        return messages.low_thrust(problem)
    if code == codes.NO_PROPELLANT:
        return messages.missing_propellant(problem, propellant_needed)
    if code == codes.AT_REST_ON_GROUND:
        return messages.AT_REST
    if code == codes.BELOW_STOPPING_CURVE:
        return messages.below_stopping_curve(impact_speed_immediate_burn(problem))
    return applies(problem) or f"no admissible solution (code {code})"


def impact_speed_immediate_burn(problem: SoftLanding) -> float:
    """Touchdown speed (m/s) of a full burn from t = 0, for the below-the-curve message."""
    veh, env, init = problem.vehicle, problem.environment, problem.initial
    a_thrust = veh.max_thrust / veh.mass
    H, V, g = init.altitude, init.velocity, env.gravity
    if problem.variant == "constant-mass":
        return float(landing_constant_mass.impact_speed_immediate_burn(H, V, g, a_thrust))
    if problem.variant == "constant-mass-drag":
        xi = np.sqrt(env.drag_coefficient / veh.mass)
        return float(landing_drag.impact_speed_immediate_burn(H, V, g, a_thrust, xi))
    from ..shooting.landing_flight import immediate_burn_impact_speed

    return immediate_burn_impact_speed(problem)


def solve(problem: SoftLanding) -> Result:
    """The closed-form answer for one problem (status UNVERIFIED until verified)."""
    start = time.perf_counter()
    veh, env, init = problem.vehicle, problem.environment, problem.initial
    out = solve_batch(
        altitude=init.altitude,
        velocity=init.velocity,
        mass=veh.mass,
        exhaust_velocity=veh.exhaust_velocity,
        max_mass_flow=veh.max_mass_flow,
        gravity=env.gravity,
        drag_coefficient=env.drag_coefficient,
        dry_mass=veh.dry_mass,
        constant_mass=veh.constant_mass,
    )
    values = {name: float(out[name]) for name in out if name != "code"}
    code = int(out["code"])
    stats = {"wall_time": time.perf_counter() - start}
    if code != codes.OK:
        reason = infeasibility_reason(problem, code, values["propellant_used"])
        return Result(problem.kind, METHOD, Status.INFEASIBLE, reason, stats=stats)
    values["burn_time"] = values["final_time"] - values["switch_time"]
    message = f"closed form ({problem.variant})"
    return Result(problem.kind, METHOD, Status.UNVERIFIED, message, values, stats=stats)
