"""One grid point, solved alone: its row of the sweep table.

The point's values go into the base scenario document, which is validated and solved
exactly as `flightopt solve` would (same method, same options, same verification).
Nothing a point does stops the sweep: bad parameters, a time limit, even a bug in a
solver become the point's status and message.
"""

from __future__ import annotations

import time
from pathlib import Path
from typing import Any

from ..api import solve
from ..errors import FlightoptError
from ..io import scenario as scenario_io
from .table import worst_ratio
from .time_limit import PointTimeout, time_limit


def solve_point(
    document: dict[str, Any], base_dir: Path, timeout: float | None = None
) -> dict[str, Any]:
    """The row (without ``point`` and the swept values) of one scenario document."""
    start = time.perf_counter()
    row: dict[str, Any] = {}
    try:
        with time_limit(timeout):
            scenario = scenario_io.from_dict(document, base_dir)
            result = solve(scenario.problem, method=scenario.method, **scenario.options)
    except PointTimeout:
        row.update(status="timeout", message=f"stopped at the time limit of {timeout:g} s")
    except FlightoptError as exc:
        row.update(status="invalid-input", message=str(exc))
    except Exception as exc:  # a bug in flightopt: record it, keep the sweep going
        row.update(status="internal-error", message=f"{type(exc).__name__}: {exc}")
    else:
        row.update(status=result.status.value, message=result.message, method=result.method)
        row.update({k: float(v) for k, v in result.quantities.items()})
        check = result.verification
        if check is not None:
            row.update(
                verified=bool(check.passed),
                verification_method=check.method,
                verification_worst=worst_ratio(dict(check.errors), dict(check.tolerances)),
                verification_errors=[(k, float(v)) for k, v in check.errors.items()],
            )
    row["solve_time"] = time.perf_counter() - start
    return row
