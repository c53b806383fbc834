"""Checks shared by the problem dataclasses; each raises `InvalidInputError(key, rule)`."""

from __future__ import annotations

import math

from ..errors import InvalidInputError


def number(key: str, value: object) -> float:
    """`value` as a float; it must be a finite real number (bool is not a number here)."""
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise InvalidInputError(key, "must be a number", value)
    if not math.isfinite(value):
        raise InvalidInputError(key, "must be a finite number, not NaN or infinity", value)
    return float(value)


def positive(key: str, value: object) -> float:
    x = number(key, value)
    if x <= 0:
        raise InvalidInputError(key, "must be > 0", x)
    return x


def nonnegative(key: str, value: object) -> float:
    x = number(key, value)
    if x < 0:
        raise InvalidInputError(key, "must be >= 0", x)
    return x


def flag(key: str, value: object) -> bool:
    if not isinstance(value, bool):
        raise InvalidInputError(key, "must be true or false", value)
    return value


def choice(key: str, value: object, options: tuple[str, ...]) -> str:
    if value not in options:
        listed = ", ".join(f'"{o}"' for o in options)
        raise InvalidInputError(key, f"must be one of {listed}", value)
    return value  # type: ignore[return-value]
