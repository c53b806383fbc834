"""Independent checks of solver answers: re-simulate the controls, recompute residuals."""

from __future__ import annotations

from ..result import Result, Verification
from . import evasion, evasion_path, landing, max_range, ocp, zermelo

VERIFIERS = {
    "soft-landing": landing.verify,
    "zermelo": zermelo.verify,
    "max-range": max_range.verify,
    "evasion": lambda problem, result: (
        evasion_path.verify if problem.mode == "speed-on-path" else evasion.verify
    )(problem, result),
}


def verify(problem, result: Result) -> Verification:
    """Re-simulate `result`'s controls for `problem` and check its boundary conditions.

    A collocation answer (one that carries its `solution`) is re-flown as the general
    optimal-control problem it solved, whatever the problem class.
    """
    if result.solution is not None:
        return ocp.verify_solution(result.solution, result.solution.tolerance)
    return VERIFIERS[problem.kind](problem, result)


__all__ = ["verify"]
