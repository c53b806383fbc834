"""Scenario schema of `problem = "max-range"` (MODELS.md §3; seed 002 §4.2)."""

from __future__ import annotations

from typing import Any

from ..problems.landing import Vehicle
from ..problems.max_range import MaxRange
from ._schema import SOLVER, Key, number

SCHEMA: dict[str, dict[str, Key]] = {
    "vehicle": {
        "mass": number("kg", "a mass"),
        "exhaust_velocity": number("m/s", "a speed"),
        "max_mass_flow": number("kg/s", "a mass flow"),
        # Required: without a dry mass the range is unbounded (see MaxRange).
        "dry_mass": number("kg", "a mass"),
    },
    "environment": {
        "gravity": number("m/s**2", "an acceleration", 9.81),
    },
    "solver": SOLVER,
}


def build(sections: dict[str, dict[str, Any]], base_dir=None) -> MaxRange:
    return MaxRange(
        vehicle=Vehicle(**sections["vehicle"]),
        gravity=sections["environment"]["gravity"],
    )
