"""Problem classes stated as optimal-control problems for the collocation layer.

Each module gives `ocp(problem)` (cached, so that repeated solves of one problem reuse
the built NLP), `quantities(problem, outcome)`, the problem's named results read off
the collocation answer, and optionally `DEFAULT_INTERVALS` (mesh intervals per phase
when the user gives none), `applies(problem)` (None, or why collocation does not
apply) and `infeasibility(problem)` (a physical reason the problem has no solution, or
None; quoted when IPOPT fails); `solve_formulated` turns them into a `Result`.
"""

from __future__ import annotations

from dataclasses import replace

from ....result import Result, Status
from .. import (
    OPTIONS,
    events_of,
    failure_result,
    solve_problem,
    switching_agreement,
    trajectory,
)


def solve_formulated(problem, formulation, method: str, options: dict) -> Result:
    """Solve `problem` as `formulation` states it, by the collocation `method`."""
    unknown = set(options) - set(OPTIONS)
    if unknown:
        raise TypeError(f"unknown option(s) {sorted(unknown)}; collocation takes {list(OPTIONS)}")
    options = {"intervals": getattr(formulation, "DEFAULT_INTERVALS", 50), **options}
    out = solve_problem(formulation.ocp(problem), method, **options)
    if out.failure is not None:
        failed = failure_result(problem.kind, method, out.failure)
        explain = getattr(formulation, "infeasibility", None)
        reason = explain(problem) if explain is not None and not failed.success else None
        if reason:
            failed = replace(failed, message=f"{failed.message}. The physical reason: {reason}")
        return failed
    sol = out.solution
    message = f"IPOPT: {sol.ipopt_status} in {sol.iterations} iterations"
    if out.structure:
        message += f"; structure {out.structure}"
    if out.note:
        message += f"; {out.note}"
    stats = dict(sol.stats)
    if out.first is not None and out.first is not sol:
        stats["first_solve_iterations"] = out.first.iterations
        stats["first_solve_objective"] = out.first.objective
    traj = trajectory(sol, events=events_of(out))
    agreement = switching_agreement(sol, traj)
    if agreement is not None:
        stats["switching_function_agreement"] = agreement
    return Result(
        problem.kind,
        method,
        Status.UNVERIFIED,
        message,
        formulation.quantities(problem, out),
        trajectory=traj,
        stats=stats,
        solution=sol,
    )
