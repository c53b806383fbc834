"""Numbers with units in scenario files: ``"11 km"`` → 11000.0 (SI), via pint.

A plain TOML number is taken as SI already. The unit registry is built on first use
(it costs about 0.3 s), so scenarios without unit strings never pay for it.
"""

from __future__ import annotations

import re
from functools import cache

from ..errors import InvalidInputError

MAX_LENGTH = 100
_SAFE_POWER = re.compile(r"[A-Za-z_]\s*(\*\*|\^)\s*[-+]?\d{1,2}(?![\d.*^])")
_ANY_POWER = re.compile(r"\*\*|\^")


@cache
def _registry():
    import pint

    return pint.UnitRegistry()


def to_si(key: str, value: object, unit: str, what: str) -> object:
    """`value` in the SI `unit` if it is a string with a unit; other values unchanged.

    `what` names the dimension for messages ("a length", "a speed"); `unit` is the SI
    unit it converts to ("m", "m/s", "kg/s", "1" for dimensionless).
    """
    if not isinstance(value, str):
        return value
    if len(value) > MAX_LENGTH or len(_ANY_POWER.findall(value)) != len(_SAFE_POWER.findall(value)):
        # pint evaluates numbers exactly: "10**10**8" would run for minutes. Powers are
        # allowed only on unit names, with small integer exponents ("m/s**2", "s^-1").
        raise InvalidInputError(
            key,
            f'must be a number or a quantity with a unit like "12 {unit}"; powers '
            "only on unit names (m/s**2)",
            value,
        )
    ureg = _registry()
    try:
        quantity = ureg.Quantity(value)
    except Exception:  # pint's parser raises many types for malformed text
        raise InvalidInputError(
            key, f'must be a number or a quantity with a unit like "12 {unit}"', value
        ) from None
    try:
        magnitude = quantity.to(unit).magnitude
    except Exception:
        raise InvalidInputError(key, f"must be {what} (convertible to {unit})", value) from None
    if isinstance(magnitude, bool) or not isinstance(magnitude, int | float):
        raise InvalidInputError(key, f"must be {what} (a single real number)", value)
    try:
        return float(magnitude)
    except OverflowError:
        raise InvalidInputError(key, "must be a finite number", value) from None
