"""Results as plain data (JSON-ready dicts) — the CLI decides where they go."""

from __future__ import annotations

import dataclasses
import math
from typing import Any

from ..result import Result


def _clean(x: Any) -> Any:
    """JSON has no NaN or infinity: write them as null."""
    if isinstance(x, float) and not math.isfinite(x):
        return None
    if isinstance(x, dict):
        return {k: _clean(v) for k, v in x.items()}
    if isinstance(x, list | tuple):
        return [_clean(v) for v in x]
    return x


def result_to_dict(result: Result, problem: Any = None) -> dict[str, Any]:
    """One flat JSON object: problem, status, message, method, every named quantity of
    the problem (null when not solved), the verification and the solver statistics."""
    out: dict[str, Any] = {
        "problem": result.problem,
        "status": result.status.value,
        "success": result.success,
        "message": result.message,
        "method": result.method,
    }
    names = list(getattr(problem, "QUANTITIES", {})) or list(result.quantities)
    for name in names:
        out[name] = result.quantities.get(name)
    for name, value in result.quantities.items():
        out.setdefault(name, value)
    v = result.verification
    out["verification"] = (
        None
        if v is None
        else {
            "passed": v.passed,
            **{k: float(e) for k, e in v.errors.items()},
            "tolerances": dict(v.tolerances),
            "method": v.method,
            "message": v.message,
        }
    )
    out["stats"] = dict(result.stats)
    if problem is not None and dataclasses.is_dataclass(problem):
        out["parameters"] = dataclasses.asdict(problem)
    return _clean(out)
