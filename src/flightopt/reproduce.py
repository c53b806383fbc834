"""The published numbers, recomputed: one row per printed value with a verdict.

Verdicts: ``match`` — the computed value agrees with the printed one to the printed
digits; ``erratum`` — the source is wrong, the computed value agrees with the corrected
one, and `evidence` shows what re-simulating the printed value gives; ``approximate`` —
the printed value is itself a numerical approximation (a collocation), and `evidence`
says to how many decimals it agrees with the verified answer; ``mismatch`` — a flightopt
bug (the computed value agrees with none of these).
"""

from __future__ import annotations

from collections.abc import Collection
from dataclasses import dataclass

from .api import solve
from .problems._reference import PublishedCase
from .problems.evasion_cases import CASES as EVASION_CASES
from .problems.evasion_path_cases import CASES as EVASION_PATH_CASES
from .problems.landing_cases import CASES as LANDING_CASES
from .problems.ocp_cases import CASES as OCP_CASES
from .problems.zermelo_cases import CASES as ZERMELO_CASES
from .result import Result, Status
from .verification.landing import simulate


@dataclass(frozen=True)
class Row:
    source: str
    case: str
    quantity: str
    published: float
    computed: float | None
    verdict: str
    corrected: float | None = None
    evidence: str = ""
    decimals: int = 4
    unit: str = ""
    method: str = ""

    def as_dict(self) -> dict:
        return {
            "source": self.source,
            "case": self.case,
            "quantity": self.quantity,
            "published": self.published,
            "computed": self.computed,
            "verdict": self.verdict,
            "corrected": self.corrected,
            "evidence": self.evidence,
            "unit": self.unit,
            "method": self.method,
        }


def _landing_evidence(case: PublishedCase) -> str:
    """Fly the printed (t*, T) and say where the rocket is at T."""
    printed = {r.quantity: r.printed for r in case.references}
    t_switch, t_final = printed["switch_time"], printed["final_time"]
    _, end = simulate(case.problem, t_switch, t_final)
    return (
        f"re-simulating the printed t* = {t_switch} s, T = {t_final} s gives "
        f"y(T) = {end[0]:.1f} m, v(T) = {end[1]:.3f} m/s: it does not land"
    )


def _zermelo_evidence(case: PublishedCase) -> str:
    """List the extremals through the target, each flown by the re-simulation."""
    import math

    from .solvers.shooting.zermelo import extremals, heading_law
    from .verification import verify

    parts = []
    found = extremals(case.problem)
    for T, h in found:
        claim = Result(
            "zermelo",
            "shooting",
            Status.UNVERIFIED,
            "",
            {"final_time": T},
            control_laws={"heading": heading_law(case.problem, h, T)},
        )
        miss = verify(case.problem, claim).errors["miss_distance"]
        parts.append(
            f"T = {T:.7f} s setting out at {math.degrees(h) % 360:.2f}° "
            f"(re-simulated miss {miss:.1g})"
        )
    return f"flightopt finds {len(found)} extremals through the target: " + "; ".join(parts)


@dataclass(frozen=True)
class CaseResult:
    """One published case recomputed: the case, flightopt's answer, and its rows."""

    case: PublishedCase
    result: Result
    rows: tuple[Row, ...]


def _case_result(case: PublishedCase, evidence) -> CaseResult:
    result = solve(case.problem, case.method, **dict(case.options))
    units = getattr(case.problem, "QUANTITIES", {})
    rows = []
    for ref in case.references:
        # An infeasible answer still carries the numbers of its verdict (the bound a
        # published "no solution" is decided by).
        readable = result.success or result.status is Status.INFEASIBLE
        computed = result.quantities.get(ref.quantity) if readable else None
        corrected = None
        note = ""
        if computed is None:
            verdict, note = "mismatch", f"not solved: {result.message}"
        elif ref.agrees(computed):
            verdict = "match"
        elif ref.corrected is not None and ref.agrees(computed, with_corrected=True):
            verdict, corrected = "erratum", ref.corrected
            note = f"{ref.erratum}; {evidence(case)}"
        elif ref.approximate:
            verdict = "approximate"
            note = (
                f"{ref.approximate}; agrees to {ref.digits_agreeing(computed)} of its "
                f"{ref.decimals} printed decimals"
            )
        else:
            verdict = "mismatch"
        rows.append(
            Row(
                ref.source,
                case.id,
                ref.quantity,
                ref.printed,
                computed,
                verdict,
                corrected,
                note,
                ref.decimals,
                units.get(ref.quantity, ""),
                result.method,
            )
        )
    return CaseResult(case, result, tuple(rows))


def case_results(only: Collection[str] | None = None) -> list[CaseResult]:
    """Every published case recomputed (or those whose id is in `only`), in source order;
    a report draws each answer."""
    groups = (
        (LANDING_CASES, _landing_evidence),
        (ZERMELO_CASES, _zermelo_evidence),
        (OCP_CASES, _no_evidence),
        (EVASION_CASES, _evasion_evidence),
        (EVASION_PATH_CASES, _no_evidence),
    )
    return [
        _case_result(case, evidence)
        for cases, evidence in groups
        for case in cases
        if only is None or case.id in only
    ]


def rows() -> list[Row]:
    """Every published value flightopt reproduces, in source order."""
    return [row for c in case_results() for row in c.rows]


def _no_evidence(case: PublishedCase) -> str:
    return ""


def _evasion_evidence(case: PublishedCase) -> str:
    """The constant-speed path re-flown: its risk R = C²T fixes C independently."""
    import math

    from .verification import verify

    result = solve(case.problem, case.method)
    check = verify(case.problem, result)
    risk = result["risk"]
    return (
        f"the path re-flown (miss {check.errors.get('miss_distance', math.nan):.1g} m) has risk "
        f"{risk:.7f} = C²T, so C = sqrt(R/T) = {math.sqrt(risk / case.problem.duration):.6f}"
    )
