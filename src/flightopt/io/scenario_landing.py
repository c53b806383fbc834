"""Scenario schema of `problem = "soft-landing"` (MODELS.md §2)."""

from __future__ import annotations

from typing import Any

from ..problems.landing import Environment, InitialState, SoftLanding, Vehicle
from ._schema import SOLVER, Key, number

SCHEMA: dict[str, dict[str, Key]] = {
    "vehicle": {
        "mass": number("kg", "a mass"),
        "exhaust_velocity": number("m/s", "a speed"),
        "max_mass_flow": number("kg/s", "a mass flow"),
        "dry_mass": number("kg", "a mass", 0.0),
        "constant_mass": Key(False),
    },
    "environment": {
        "gravity": number("m/s**2", "an acceleration", 9.81),
        "gravity_model": Key("constant"),
        "planet_radius": number("m", "a length", Environment.planet_radius),
        "drag_coefficient": number("kg/m", "a drag coefficient", 0.0),
        "drag_decay": number("1/m", "an inverse length", 0.0),
    },
    "initial": {
        "altitude": number("m", "a length"),
        "velocity": number("m/s", "a speed", 0.0),
    },
    "solver": SOLVER,
}


def build(sections: dict[str, dict[str, Any]], base_dir=None) -> SoftLanding:
    return SoftLanding(
        vehicle=Vehicle(**sections["vehicle"]),
        initial=InitialState(**sections["initial"]),
        environment=Environment(**sections["environment"]),
    )
