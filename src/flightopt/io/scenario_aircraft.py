"""Scenario schema of `problem = "aircraft-climb"` (seed 001 §5): the aircraft, the
initial and target level-flight states, the objective.

Dimensionless numbers have the unit "1", so that they pass through the same conversion
(a TOML integer too large for a float is an input error, not an overflow). Every
`[aircraft]` key defaults to the illustrative mid-size jet of
`flightopt.problems.aircraft`; `[initial]` and `[target]` must be given.
"""

from __future__ import annotations

from typing import Any

from ..problems.aircraft import Aircraft, AircraftClimb, FlightState
from ._schema import SOLVER, Key, number

_JET = Aircraft()
_ENV = AircraftClimb()


def _state() -> dict[str, Key]:
    return {"altitude": number("m", "a length"), "speed": number("m/s", "a speed")}


SCHEMA: dict[str, dict[str, Key]] = {
    "aircraft": {
        "mass": number("kg", "a mass", _JET.mass),
        "wing_area": number("m**2", "an area", _JET.wing_area),
        "cd0": number("1", "a number", _JET.cd0),
        "induced_drag_factor": number("1", "a number", _JET.induced_drag_factor),
        "cl_max": number("1", "a number", _JET.cl_max),
        "max_thrust": number("N", "a force", _JET.max_thrust),
        "tsfc": number("kg/N/s", "a thrust-specific fuel consumption", _JET.tsfc),
        "fuel_mass": number("kg", "a mass", _JET.fuel_mass),
        "max_load_factor": number("1", "a number", _JET.max_load_factor),
        "max_speed": number("m/s", "a speed", _JET.max_speed),
    },
    "initial": _state(),
    "target": _state(),
    "objective": {"minimise": Key(_ENV.objective)},
    "environment": {
        "gravity": number("m/s**2", "an acceleration", _ENV.gravity),
        "sea_level_density": number("kg/m**3", "a density", _ENV.sea_level_density),
        "scale_height": number("m", "a length", _ENV.scale_height),
    },
    "solver": SOLVER,
}


def build(sections: dict[str, dict[str, Any]], base_dir=None) -> AircraftClimb:
    return AircraftClimb(
        aircraft=Aircraft(**sections["aircraft"]),
        initial=FlightState(**sections["initial"]),
        target=FlightState(**sections["target"]),
        objective=sections["objective"]["minimise"],
        **sections["environment"],
    )
