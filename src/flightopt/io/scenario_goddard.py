"""Scenario schema of `problem = "goddard"`: COPS 3.0's normalised Goddard rocket.

The problem is stated in COPS's normalised units (h0 = m0 = g0 = 1), so its numbers are
plain (dimensionless) and every key defaults to COPS's value.
"""

from __future__ import annotations

from typing import Any

from ..errors import InvalidInputError
from ..problems.goddard import Goddard
from ._schema import SOLVER, Key

_DEFAULTS = Goddard()
SCHEMA: dict[str, dict[str, Key]] = {
    "rocket": {
        name: Key(getattr(_DEFAULTS, name))
        for name in (
            "initial_altitude",
            "initial_velocity",
            "initial_mass",
            "gravity",
            "max_thrust",
            "drag_coefficient",
            "drag_decay",
            "exhaust_velocity",
            "final_mass",
        )
    },
    "solver": SOLVER,
}


def build(sections: dict[str, dict[str, Any]], base_dir=None) -> Goddard:
    try:
        return Goddard(**sections["rocket"])
    except InvalidInputError as exc:  # the dataclass names its field; the file has [rocket]
        raise InvalidInputError(f"rocket.{exc.key}", exc.rule, exc.value) from None
