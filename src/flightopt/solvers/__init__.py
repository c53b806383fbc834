"""Solvers: each returns a `Result` with status UNVERIFIED (or a failure); `flightopt.solve`
adds the verification. `run(problem, method)` is the one dispatch point.

A method is registered per problem kind with a function that says whether it applies
(None) or why not (a reason the user can act on).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from ..errors import InvalidInputError, UnknownMethodError
from ..result import Result
from . import collocation
from .closed_form import evasion as evasion_closed_form
from .closed_form import landing as landing_closed_form
from .closed_form import max_range as max_range_closed_form
from .closed_form import zermelo as zermelo_closed_form
from .collocation.formulations import aircraft as aircraft_collocation
from .collocation.formulations import descent as descent_collocation
from .collocation.formulations import evasion as evasion_collocation
from .collocation.formulations import goddard as goddard_collocation
from .collocation.formulations import landing as landing_collocation
from .collocation.formulations import max_range as max_range_collocation
from .collocation.formulations import solve_formulated
from .shooting import landing as landing_shooting
from .shooting import zermelo as zermelo_shooting


@dataclass(frozen=True)
class Method:
    name: str
    solve: Callable[..., Result]
    applies: Callable[[object], str | None]
    options: tuple[str, ...] = ()
    """The keyword options `solve` accepts (collocation: intervals, refine, guess, tolerance)."""


def _always(problem) -> None:
    return None


TRANSCRIPTIONS = (
    ("collocation", "hermite-simpson"),
    ("hermite-simpson", "hermite-simpson"),
    ("radau", "radau"),
    ("trapezoidal", "trapezoidal"),
)
"""Collocation method names: ``collocation`` is Hermite–Simpson, the default."""


def _collocation_methods(formulation=None) -> tuple[Method, ...]:
    """The collocation methods of a problem class stated by `formulation` (a module with
    `ocp(problem)` and `quantities(problem, outcome)`), or of a general OCP (None)."""

    def make(transcription: str):
        if formulation is None:
            return lambda problem, **options: collocation.solve(problem, transcription, **options)

        def solve(problem, **options):
            return solve_formulated(problem, formulation, transcription, options)

        return solve

    applies = getattr(formulation, "applies", _always)
    return tuple(
        Method(name, make(tr), applies, collocation.OPTIONS) for name, tr in TRANSCRIPTIONS
    )


def _evasion_general(transcription: str):
    """Seed 003's general functional: one collocation per candidate winding."""
    return lambda problem, **options: evasion_collocation.solve(problem, transcription, options)


METHODS: dict[str, tuple[Method, ...]] = {
    "soft-landing": (
        Method("closed-form", landing_closed_form.solve, landing_closed_form.applies),
        Method("shooting", landing_shooting.solve, landing_shooting.applies),
        *_collocation_methods(landing_collocation),
    ),
    "zermelo": (
        Method("closed-form", zermelo_closed_form.solve, zermelo_closed_form.applies),
        Method("shooting", zermelo_shooting.solve, zermelo_shooting.applies),
    ),
    "goddard": _collocation_methods(goddard_collocation),
    "powered-descent": _collocation_methods(descent_collocation),
    "aircraft-climb": _collocation_methods(aircraft_collocation),
    "max-range": (
        Method("closed-form", max_range_closed_form.solve, max_range_closed_form.applies),
        *_collocation_methods(max_range_collocation),
    ),
    "evasion": (
        Method("closed-form", evasion_closed_form.solve, evasion_closed_form.applies),
        *(
            Method(name, _evasion_general(tr), evasion_collocation.applies, collocation.OPTIONS)
            for name, tr in TRANSCRIPTIONS
        ),
    ),
    "ocp": _collocation_methods(),
}
"""Methods per problem kind, in the order `method="auto"` tries them."""


def methods_for(problem) -> tuple[Method, ...]:
    try:
        return METHODS[problem.kind]
    except (KeyError, AttributeError):
        raise UnknownMethodError(f"no solver knows the problem {problem!r}") from None


def choose(problem, method: str = "auto") -> Method:
    """The method that will solve `problem`: the named one, or the first that applies."""
    candidates = methods_for(problem)
    names = [m.name for m in candidates]
    if method == "auto":
        for m in candidates:
            if m.applies(problem) is None:
                return m
        raise UnknownMethodError(f"no method applies to this {problem.kind} problem")
    for m in candidates:
        if m.name == method:
            reason = m.applies(problem)
            if reason is not None:
                others = [n for n in names if n != method]
                raise UnknownMethodError(
                    f"method '{method}' does not apply: {reason}; use method='auto'"
                    + (f" or one of {', '.join(repr(n) for n in others)}" if others else "")
                )
            return m
    raise UnknownMethodError(
        f"unknown method '{method}' for {problem.kind}; choose 'auto' or one of "
        + ", ".join(repr(n) for n in names)
    )


def run(problem, method: str = "auto", **options) -> Result:
    """Solve without verification (see `flightopt.solve` for the verified answer)."""
    chosen = choose(problem, method)
    unknown = sorted(set(options) - set(chosen.options))
    if unknown:
        takes = f"it takes {', '.join(chosen.options)}" if chosen.options else "it takes no options"
        raise InvalidInputError(
            f"solver.{unknown[0]}",
            f"does not apply to method '{chosen.name}' ({takes}); "
            "collocation methods take intervals, refine, guess, tolerance",
        )
    return chosen.solve(problem, **options)
