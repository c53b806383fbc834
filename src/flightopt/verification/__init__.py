"""Independent checks of solver answers: re-simulate the controls, recompute residuals."""

from __future__ import annotations

from ..result import Result, Verification
from . import landing, zermelo

VERIFIERS = {"soft-landing": landing.verify, "zermelo": zermelo.verify}


def verify(problem, result: Result) -> Verification:
    """Re-simulate `result`'s controls for `problem` and check its boundary conditions."""
    return VERIFIERS[problem.kind](problem, result)


__all__ = ["verify"]
