"""Scenario files: TOML → validated problem dataclass (units converted to SI).

Each problem kind has a schema: its sections, their keys, the SI unit of each number and
its default. Anything not in the schema is rejected with the key named (and the nearest
allowed key suggested); the physical rules are checked by the problem dataclass itself.
All errors are `InvalidInputError` whose message starts with the dotted key.
"""

from __future__ import annotations

import difflib
import tomllib
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ..errors import FlightoptError, InvalidInputError
from ..models import wind
from ..problems import _validate as check
from ..problems.landing import Environment, InitialState, SoftLanding, Vehicle
from ..problems.zermelo import Point, Zermelo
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


SOFT_LANDING_SCHEMA: dict[str, dict[str, Key]] = {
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
    "solver": {"method": Key("auto")},
}


def _build_soft_landing(sections: dict[str, dict[str, Any]]) -> SoftLanding:
    return SoftLanding(
        vehicle=Vehicle(**sections["vehicle"]),
        initial=InitialState(**sections["initial"]),
        environment=Environment(**sections["environment"]),
    )


def _point() -> dict[str, Key]:
    return {"x": number("m", "a length"), "y": number("m", "a length")}


ZERMELO_SCHEMA: dict[str, Any] = {
    "vehicle": {"airspeed": number("m/s", "a speed")},
    "wind": Variant(
        "model",
        {
            "uniform": {"u": number("m/s", "a speed", 0.0), "v": number("m/s", "a speed", 0.0)},
            "linear-shear": {"rate": number("1/s", "a rate")},
            "rankine-vortex": {
                "x0": number("m", "a length", 0.0),
                "y0": number("m", "a length", 0.0),
                "circulation": number("m**2/s", "a circulation"),
                "core_radius": number("m", "a length"),
            },
            "expression": {"u": Key("0"), "v": Key("0")},
            "grid": {"file": Key(), "u": Key("u"), "v": Key("v")},
        },
    ),
    "start": _point(),
    "target": _point(),
    "solver": {"method": Key("auto")},
}


def _wind(spec: dict[str, Any], base_dir: Path):
    """The wind field of a `[wind]` section (its keys already checked against the model)."""
    model = spec.pop("model")
    if model in ("uniform", "linear-shear", "rankine-vortex"):
        numbers = {key: check.number(f"wind.{key}", value) for key, value in spec.items()}
        if model == "uniform":
            return wind.Uniform(**numbers)
        if model == "linear-shear":
            return wind.LinearShear(**numbers)
        check.positive("wind.core_radius", numbers["core_radius"])
        return wind.RankineVortex(**numbers)
    if model == "expression":
        from ..models.wind_expression import Expression

        for key in ("u", "v"):
            if not isinstance(spec[key], str | int | float) or isinstance(spec[key], bool):
                raise InvalidInputError(f"wind.{key}", "must be a formula (a string)", spec[key])
        return Expression(str(spec["u"]), str(spec["v"]))
    from .wind_netcdf import read_grid

    if not isinstance(spec["file"], str):
        raise InvalidInputError("wind.file", "must be a file name (a string)", spec["file"])
    return read_grid(base_dir / spec["file"], u=spec["u"], v=spec["v"])


def _build_zermelo(sections: dict[str, dict[str, Any]], base_dir: Path) -> Zermelo:
    return Zermelo(
        airspeed=sections["vehicle"]["airspeed"],
        wind=_wind(dict(sections["wind"]), base_dir),
        start=Point(**sections["start"]),
        target=Point(**sections["target"]),
    )


PROBLEMS = {
    "soft-landing": (SOFT_LANDING_SCHEMA, lambda sections, base_dir: _build_soft_landing(sections)),
    "zermelo": (ZERMELO_SCHEMA, _build_zermelo),
}
TOP_LEVEL = ("problem", "title")


@dataclass(frozen=True)
class Scenario:
    """A loaded scenario: the problem, the solver options and the document as given."""

    problem: Any
    method: str
    title: str
    document: dict[str, Any]
    """The TOML document as written (units unconverted), for reports."""


def _unknown(key: str, allowed: list[str]) -> InvalidInputError:
    name = key.rsplit(".", 1)[-1]
    near = difflib.get_close_matches(name, allowed, n=1)
    hint = f"; did you mean '{near[0]}'?" if near else f"; allowed: {', '.join(allowed)}"
    return InvalidInputError(key, "unknown key" + hint)


def _section(name: str, given: Any, keys: dict[str, Key] | Variant) -> dict[str, Any]:
    if given is None:
        given = {}
    if not isinstance(given, dict):
        raise InvalidInputError(name, f"must be a table ([{name}])", given)
    if isinstance(keys, Variant):
        keys = keys.keys_for(name, given)
    for key in given:
        if key not in keys:
            raise _unknown(f"{name}.{key}", list(keys))
    values = {}
    for key, spec in keys.items():
        dotted = f"{name}.{key}"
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


def from_dict(document: dict[str, Any], base_dir: Path | None = None) -> Scenario:
    """Validate a parsed scenario document and build its problem; files it names (a wind
    grid) are looked up relative to `base_dir` (default: the working directory)."""
    if not isinstance(document, dict):
        raise InvalidInputError("scenario", "must be a TOML table", document)
    kind = document.get("problem")
    if not isinstance(kind, str) or kind not in PROBLEMS:
        kinds = ", ".join(f'"{k}"' for k in PROBLEMS)
        rule = "required" if kind is None else "unknown problem"
        raise InvalidInputError("problem", f"{rule}; one of {kinds}", kind)
    schema, build = PROBLEMS[kind]
    for key in document:
        if key not in TOP_LEVEL and key not in schema:
            raise _unknown(key, [*TOP_LEVEL, *schema])
    title = document.get("title", "")
    if not isinstance(title, str):
        raise InvalidInputError("title", "must be a string", title)
    sections = {name: _section(name, document.get(name), keys) for name, keys in schema.items()}
    method = sections.pop("solver")["method"]
    if not isinstance(method, str):
        raise InvalidInputError("solver.method", "must be a string", method)
    return Scenario(build(sections, base_dir or Path()), method, title, document)


def loads(text: str, base_dir: Path | None = None) -> Scenario:
    """Parse and validate a scenario from TOML text."""
    try:
        document = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise InvalidInputError("scenario", f"is not valid TOML: {exc}") from None
    return from_dict(document, base_dir)


def load(path: str | Path) -> Scenario:
    """Read, parse and validate a scenario file."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise FlightoptError(f"scenario file not found: {path}") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise FlightoptError(f"cannot read scenario file {path}: {exc}") from None
    return loads(text, path.parent)
