"""Scenario schema of `problem = "zermelo"` (MODELS.md §4): airspeed, wind model, ends."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from ..errors import InvalidInputError
from ..models import wind
from ..problems import _validate as check
from ..problems.zermelo import Point, Zermelo
from ._schema import SOLVER, Key, Variant, number


def _point() -> dict[str, Key]:
    return {"x": number("m", "a length"), "y": number("m", "a length")}


SCHEMA: dict[str, Any] = {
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
    "solver": SOLVER,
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


def build(sections: dict[str, dict[str, Any]], base_dir: Path) -> Zermelo:
    return Zermelo(
        airspeed=sections["vehicle"]["airspeed"],
        wind=_wind(dict(sections["wind"]), base_dir),
        start=Point(**sections["start"]),
        target=Point(**sections["target"]),
    )
