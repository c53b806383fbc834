"""Results read back from the JSON that `flightopt solve --json` prints.

A report can then be drawn from a saved result without solving again: the JSON carries
the answer, its verification, the trajectory samples and the scenario as given (see
`output.result_document`), from which the problem is rebuilt.
"""

from __future__ import annotations

import json
import math
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import FlightoptError
from ..result import Result, Status, Trajectory, Verification

REQUIRED = ("problem", "status", "message", "method")
"""The keys every flightopt result has; a JSON without them is something else."""
_VERIFICATION_KEYS = ("passed", "tolerances", "method", "message")


def read(path: str | Path) -> dict[str, Any]:
    """Read and check a result JSON file; every way it can be wrong is a FlightoptError
    that names the file."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise FlightoptError(f"result file not found: {path}") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise FlightoptError(f"cannot read result file {path}: {exc}") from None
    try:
        data = json.loads(text)
    except json.JSONDecodeError as exc:
        raise FlightoptError(f"{path}: not JSON ({exc})") from None
    check(data, str(path))
    return data


def check(data: Any, name: str = "result") -> None:
    """Raise a FlightoptError unless `data` looks like a flightopt result."""
    hint = "write one with `flightopt solve SCENARIO --json > result.json`"
    if not isinstance(data, dict):
        raise FlightoptError(f"{name}: not a flightopt result (a JSON object); {hint}")
    missing = [k for k in REQUIRED if not isinstance(data.get(k), str)]
    if missing:
        raise FlightoptError(
            f"{name}: not a flightopt result (no {', '.join(repr(k) for k in missing)}); {hint}"
        )
    if data["status"] not in {s.value for s in Status}:
        raise FlightoptError(f"{name}: unknown status {data['status']!r}")
    for key in ("verification", "trajectory", "scenario", "stats", "units"):
        if data.get(key) is not None and not isinstance(data[key], dict):
            raise FlightoptError(f"{name}: {key!r} must be a JSON object")


def _array(values: Any) -> np.ndarray:
    # JSON has no NaN: output._clean wrote it as null, which float arrays read as NaN.
    return np.array(values, dtype=float)


def trajectory(data: dict[str, Any] | None) -> Trajectory | None:
    """The Trajectory of `output.trajectory_to_dict`, or None."""
    if not data:
        return None
    try:
        t = _array(data["t"])

        def arrays(key: str) -> dict[str, np.ndarray]:
            return {k: _array(v) for k, v in (data.get(key) or {}).items()}

        states, controls = arrays("states"), arrays("controls")
        costates, switching = arrays("costates"), arrays("switching")
        events = {k: float("nan") if v is None else float(v) for k, v in data["events"].items()}
    except (KeyError, TypeError, ValueError, AttributeError) as exc:
        raise FlightoptError(f"the result's trajectory is malformed ({exc!r})") from None
    for name, values in {**states, **controls, **costates, **switching}.items():
        if values.shape != t.shape:
            raise FlightoptError(
                f"the result's trajectory is malformed: {name} has {values.size} samples, "
                f"t has {t.size}"
            )
    return Trajectory(t, states, controls, events, costates, switching)


def _verification(data: dict[str, Any] | None) -> Verification | None:
    if data is None:
        return None
    errors = {
        k: math.nan if v is None else float(v)
        for k, v in data.items()
        if k not in _VERIFICATION_KEYS
    }
    tolerances = {k: math.nan if v is None else float(v) for k, v in data["tolerances"].items()}
    return Verification(
        bool(data["passed"]),
        errors,
        tolerances,
        data.get("message", ""),
        data.get("method", "solve_ivp"),
    )


def result(data: dict[str, Any]) -> Result:
    """The Result a checked JSON describes (no `control_laws` or raw `solution`: those
    are functions and solver objects, not data)."""
    check(data)
    units = data.get("units") or {}
    names = list(units) or [k for k in data if isinstance(data[k], int | float)]
    quantities = {
        k: float(data[k])
        for k in names
        if isinstance(data.get(k), int | float) and not isinstance(data[k], bool)
    }
    try:
        verification = _verification(data.get("verification"))
        return Result(
            data["problem"],
            data["method"],
            Status(data["status"]),
            data["message"],
            quantities,
            verification,
            trajectory(data.get("trajectory")),
            dict(data.get("stats") or {}),
        )
    except (KeyError, TypeError, ValueError) as exc:
        raise FlightoptError(f"not a consistent flightopt result ({exc})") from None


def scenario(data: dict[str, Any], base_dir: Path | None = None):
    """The Scenario the result was solved from, rebuilt from the document it carries
    (files it names, a wind grid, relative to the scenario file it records, or to
    `base_dir`); None when the JSON carries none."""
    from . import scenario as scenario_io

    given = data.get("scenario") or {}
    document = given.get("document")
    if not isinstance(document, dict):
        return None
    if base_dir is None:
        base_dir = Path(given.get("file") or ".").parent
    try:
        loaded = scenario_io.from_dict(document, base_dir)
    except FlightoptError as exc:
        raise FlightoptError(f"the result's scenario does not load again: {exc}") from None
    text = given.get("text")
    return replace(loaded, text=text) if isinstance(text, str) else loaded
