"""Scenario schema of `problem = "powered-descent"` (2-D or 3-D soft landing at a point).

The start is 3-D when `[initial] z` is given (then `vz` and `[target] z` default to 0);
`[constraints] glide_slope` (degrees above the horizontal) is off unless given.
"""

from __future__ import annotations

from typing import Any

from ..problems.descent import DescentStart, LandingSite, PoweredDescent
from ..problems.landing import Environment, Vehicle
from ._schema import SOLVER, Key, number

SCHEMA: dict[str, dict[str, Key]] = {
    "vehicle": {
        "mass": number("kg", "a mass"),
        "exhaust_velocity": number("m/s", "a speed"),
        "max_mass_flow": number("kg/s", "a mass flow"),
        "dry_mass": number("kg", "a mass", 0.0),
        "min_mass_flow": number("kg/s", "a mass flow", 0.0),
    },
    "environment": {
        "gravity": number("m/s**2", "an acceleration", 9.81),
        "drag_coefficient": number("kg/m", "a drag coefficient", 0.0),
        "drag_decay": number("1/m", "an inverse length", 0.0),
    },
    "initial": {
        "x": number("m", "a length"),
        "y": number("m", "a length"),
        "z": number("m", "a length", None),
        "vx": number("m/s", "a speed", 0.0),
        "vy": number("m/s", "a speed", 0.0),
        "vz": number("m/s", "a speed", None),
    },
    "target": {
        "x": number("m", "a length", 0.0),
        "z": number("m", "a length", None),
    },
    "constraints": {
        "glide_slope": number("deg", "an angle", None),
    },
    "solver": SOLVER,
}


def build(sections: dict[str, dict[str, Any]], base_dir=None) -> PoweredDescent:
    vehicle = dict(sections["vehicle"])
    min_mass_flow = vehicle.pop("min_mass_flow")
    return PoweredDescent(
        vehicle=Vehicle(**vehicle),
        initial=DescentStart(**sections["initial"]),
        target=LandingSite(**sections["target"]),
        environment=Environment(**sections["environment"]),
        min_mass_flow=min_mass_flow,
        glide_slope_deg=sections["constraints"]["glide_slope"],
    )
