"""The problem kinds: one declaration each (`ProblemKind`), read by every dispatcher.

Adding a kind is one module here plus its pieces in their layers; see
``docs/adding-a-problem.md``. `KINDS` lists them in the order ``flightopt reproduce``
shows their published cases.
"""

from __future__ import annotations

from ..errors import UnknownMethodError
from . import (
    aircraft_climb,
    evasion,
    evasion_general,
    evasion_path,
    goddard,
    max_range,
    ocp,
    powered_descent,
    soft_landing,
    vertical_ascent,
    zermelo,
    zermelo_sphere,
)
from ._kind import FIGURES, TRANSCRIPTIONS, MethodEntry, ProblemKind, collocation, resolve

KINDS: dict[str, ProblemKind] = {
    k.name: k
    for k in (
        soft_landing.KIND,
        zermelo.KIND,
        zermelo_sphere.KIND,
        goddard.KIND,
        max_range.KIND,
        vertical_ascent.KIND,
        powered_descent.KIND,
        aircraft_climb.KIND,
        ocp.KIND,
        evasion.KIND,
        evasion_path.KIND,
        evasion_general.KIND,
    )
}
"""Every problem kind by name."""


def get(name: str) -> ProblemKind:
    """The kind called `name` (`Result.problem`); raises `UnknownMethodError` naming the
    kinds there are."""
    try:
        return KINDS[name]
    except (KeyError, TypeError):
        raise UnknownMethodError(
            f"unknown problem kind {name!r}; one of {', '.join(KINDS)}"
        ) from None


def of(problem) -> ProblemKind:
    """The kind of a problem object (its ``kind`` attribute)."""
    name = getattr(problem, "kind", None)
    if name not in KINDS:
        raise UnknownMethodError(f"no solver knows the problem {problem!r}")
    return KINDS[name]


def scenario_forms() -> dict[str, ProblemKind]:
    """``problem = "..."`` of scenario files → the first kind that reads it (kinds that
    share a form, like the three evasion problems, are told apart by the form itself)."""
    forms: dict[str, ProblemKind] = {}
    for kind in KINDS.values():
        if kind.scenario is not None:
            forms.setdefault(kind.file_name, kind)
    return forms


__all__ = [
    "FIGURES",
    "KINDS",
    "TRANSCRIPTIONS",
    "MethodEntry",
    "ProblemKind",
    "collocation",
    "get",
    "of",
    "resolve",
    "scenario_forms",
]
