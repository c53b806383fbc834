"""Outcome codes of the vectorised landing closed forms (one int8 per scenario)."""

OK = 0
LOW_THRUST = 1
"""Constant mass: thrust-to-weight ≤ 1, the burn cannot stop the fall."""
BELOW_STOPPING_CURVE = 2
"""Already too low or too fast at t = 0: even an immediate burn hits the ground."""
NO_PROPELLANT = 3
"""The burn needs more propellant than m0 − dry_mass."""
NO_CLOSED_FORM = 4
"""Variable mass with drag: no closed form; use shooting."""
AT_REST_ON_GROUND = 5
"""Altitude 0 and velocity 0: there is no descent to plan."""
