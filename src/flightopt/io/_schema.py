"""The schema language of scenario files: keys with units and defaults, variant sections.

Each problem kind describes its sections as `{section: {key: Key}}`; `section` checks a
given table against it (unknown keys named with the nearest allowed one, required keys,
units converted to SI) and returns plain SI values.
"""

from __future__ import annotations

import difflib
from dataclasses import dataclass
from typing import Any

from ..errors import InvalidInputError
from .units import to_si

REQUIRED = object()


@dataclass(frozen=True)
class Key:
    """One scenario key: its default (or REQUIRED), and for numbers the SI unit."""

    default: Any = REQUIRED
    unit: str | None = None
    what: str = ""
    """The dimension in words, for messages: "a length", "a mass flow"."""


def number(unit: str, what: str, default: Any = REQUIRED) -> Key:
    return Key(default, unit, what)


@dataclass(frozen=True)
class Variant:
    """A section whose keys depend on one of them (``[wind] model = "..."``)."""

    selector: str
    options: dict[str, dict[str, Key]]

    def keys_for(self, section: str, given: dict[str, Any]) -> dict[str, Key]:
        choice = given.get(self.selector)
        if not isinstance(choice, str) or choice not in self.options:
            listed = ", ".join(f'"{o}"' for o in self.options)
            rule = "required" if choice is None else "unknown"
            raise InvalidInputError(
                f"{section}.{self.selector}", f"{rule}; one of {listed}", choice
            )
        return {self.selector: Key(REQUIRED), **self.options[choice]}


def unknown(key: str, allowed: list[str]) -> InvalidInputError:
    name = key.rsplit(".", 1)[-1]
    near = difflib.get_close_matches(name, allowed, n=1)
    hint = f"; did you mean '{near[0]}'?" if near else f"; allowed: {', '.join(allowed)}"
    return InvalidInputError(key, "unknown key" + hint)


def section(name: str, given: Any, keys: dict[str, Key] | Variant) -> dict[str, Any]:
    if given is None:
        given = {}
    if not isinstance(given, dict):
        raise InvalidInputError(name, f"must be a table ([{name}])", given)
    if isinstance(keys, Variant):
        keys = keys.keys_for(name, given)
    for key in given:
        if key not in keys:
            raise unknown(f"{name}.{key}" if name else key, list(keys))
    values = {}
    for key, spec in keys.items():
        dotted = f"{name}.{key}" if name else key  # "" holds top-level keys
        if key not in given:
            if spec.default is REQUIRED:
                unit = f" ({spec.unit})" if spec.unit else ""
                raise InvalidInputError(dotted, f"required{unit}")
            values[key] = spec.default
            continue
        value = given[key]
        if spec.unit is not None:
            value = to_si(dotted, value, spec.unit, spec.what)
            if isinstance(value, int) and not isinstance(value, bool):
                try:
                    value = float(value)
                except OverflowError:
                    raise InvalidInputError(dotted, "must be a finite number", value) from None
        values[key] = value
    return values


TOP = ""
"""The schema entry of a problem's top-level keys (beside `problem` and `title`)."""

SOLVER: dict[str, Key] = {
    "method": Key("auto"),
    "intervals": Key(None),
}
"""The `[solver]` section every problem takes: the method, and for collocation the
number of mesh intervals per phase."""
