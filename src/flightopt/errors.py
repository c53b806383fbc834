"""The exceptions flightopt raises on purpose.

Every error a user can cause (a bad scenario file, an impossible parameter) is a
`FlightoptError`; the CLI turns it into a message and exit code 2. Anything else that
escapes is a bug in flightopt.
"""

from __future__ import annotations


class FlightoptError(Exception):
    """Base class of every error flightopt raises deliberately."""


class InvalidInputError(FlightoptError, ValueError):
    """A parameter or scenario entry breaks a rule.

    `key` names the entry (dotted, as in the scenario file: ``vehicle.mass``) and `rule`
    says what it must satisfy, so that the message tells the user what to change.
    """

    def __init__(self, key: str, rule: str, value: object = None) -> None:
        self.key = key
        self.rule = rule
        self.value = value
        got = "" if value is None else f" (got {value!r})"
        super().__init__(f"{key}: {rule}{got}")


class UnknownMethodError(FlightoptError, ValueError):
    """`solve(..., method=...)` names a method that does not exist or does not apply."""
