"""Why a soft landing has no admissible solution, in words a user can act on; one text
per reason, shared by the closed forms and the shooting (which must agree)."""

from __future__ import annotations

from ..problems.landing import SoftLanding

AT_REST = "already at rest on the ground (altitude 0, velocity 0): there is no descent"


def low_thrust(problem: SoftLanding) -> str:
    veh = problem.vehicle
    ratio = veh.max_thrust / (veh.mass * problem.environment.gravity)
    return (
        f"thrust-to-weight ratio {ratio:.3g} < 1: a constant-mass rocket cannot stop; "
        "raise vehicle.max_mass_flow or vehicle.exhaust_velocity"
    )


def missing_propellant(problem: SoftLanding, needed: float) -> str:
    return (
        f"needs {needed:.4g} kg of propellant, has {problem.vehicle.propellant:.4g} kg "
        "(vehicle.mass − vehicle.dry_mass)"
    )


def below_stopping_curve(impact_speed: float) -> str:
    return (
        "already below the stopping curve at t = 0: start the burn immediately and it "
        f"still reaches the ground at {impact_speed:.3g} m/s"
    )
