"""The closed forms of seed 003, by mode: constant speed (paper §5, `evasion_speed`) and
the speed on a given path (paper §4, `evasion_path`). Mode "general" (any pattern and
exponent) has no closed form: it is the collocation's."""

from __future__ import annotations

from ...result import Result
from . import evasion_path, evasion_speed

SOLVERS = {"constant-speed": evasion_speed, "speed-on-path": evasion_path}


def applies(problem) -> str | None:
    solver = SOLVERS.get(problem.mode)
    if solver is None:
        return (
            f'no closed form for mode = "{problem.mode}" (a general pattern or exponent): '
            'use method = "collocation"'
        )
    return solver.applies(problem)


def solve(problem) -> Result:
    return SOLVERS[problem.mode].solve(problem)
