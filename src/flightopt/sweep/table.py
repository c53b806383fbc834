"""The sweep table: one row per grid point, the same columns for every chunk.

Columns, in order: ``point`` (the index in grid order), one per swept key (SI values),
``status`` (a `Status` value, or ``invalid-input``, ``timeout``, ``internal-error``),
``message``, ``method``, the problem kind's named quantities (SI; NaN where the point has
no answer), ``verified``, ``verification_method``, ``verification_worst`` (the largest
miss/tolerance ratio: ≤ 1 passes), ``verification_errors`` (each check's miss; null
for points verified in a batch, which keep only the worst ratio) and
``solve_time`` (s). Every chunk has exactly this schema, so the folder reads as one
dataset whatever each chunk's outcomes were.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pyarrow as pa

from ..io import scenario as scenario_io
from .spec import SweepSpec

EXTRA_STATUSES = ("invalid-input", "timeout", "internal-error")
"""Outcomes a sweep records beyond `Status`: the point's parameters break a rule, it
ran past its time limit, or the solver raised (a bug in flightopt: report it)."""


def quantity_names(spec: SweepSpec) -> tuple[str, ...]:
    """The problem kind's named quantities, from a scenario built from the base."""
    problem = scenario_io.from_dict(spec.base, spec.base_dir).problem
    return tuple(getattr(problem, "QUANTITIES", {}))


def schema(spec: SweepSpec, quantities: tuple[str, ...]) -> pa.Schema:
    fields = [pa.field("point", pa.int64())]
    types = {"float": pa.float64(), "int": pa.int64(), "bool": pa.bool_(), "str": pa.string()}
    fields += [pa.field(a.name, types[a.kind]) for a in spec.axes]
    fields += [pa.field(n, pa.string()) for n in ("status", "message", "method")]
    fields += [pa.field(q, pa.float64()) for q in quantities]
    fields += [
        pa.field("verified", pa.bool_()),
        pa.field("verification_method", pa.string()),
        pa.field("verification_worst", pa.float64()),
        pa.field("verification_errors", pa.map_(pa.string(), pa.float64())),
        pa.field("solve_time", pa.float64()),
    ]
    return pa.schema(fields)


def from_columns(columns: dict[str, Any], table_schema: pa.Schema) -> pa.Table:
    """A chunk's table from arrays or lists per column (missing quantities → NaN)."""
    size = len(columns["point"])
    arrays = []
    for field in table_schema:
        values = columns.get(field.name)
        if values is None:
            values = np.full(size, np.nan) if field.type == pa.float64() else [None] * size
        if isinstance(values, pa.Array):
            arrays.append(values.cast(field.type))
            continue
        if isinstance(values, np.ndarray) and values.dtype == object:
            values = values.tolist()
        arrays.append(pa.array(values, type=field.type))
    return pa.Table.from_arrays(arrays, schema=table_schema)


def from_rows(rows: list[dict[str, Any]], table_schema: pa.Schema) -> pa.Table:
    """A chunk's table from one dict per point (keys: column names)."""
    columns = {field.name: [row.get(field.name) for row in rows] for field in table_schema}
    for field in table_schema:
        if field.type == pa.float64():
            columns[field.name] = [np.nan if v is None else v for v in columns[field.name]]
    return from_columns(columns, table_schema)


def worst_ratio(errors: dict[str, float], tolerances: dict[str, float]) -> float:
    """The largest miss/tolerance ratio (NaN counts as infinitely bad)."""
    ratios = [
        (errors[k] / tolerances[k]) if tolerances[k] > 0 else (0.0 if errors[k] == 0 else np.inf)
        for k in tolerances
        if k in errors
    ]
    ratios = [np.inf if np.isnan(r) else r for r in ratios]
    return float(max(ratios)) if ratios else float("nan")
