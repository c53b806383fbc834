"""Parameter sweeps: one scenario solved over a grid of its parameters.

>>> from flightopt import sweep
>>> spec = sweep.load("examples/sweep_landing_envelope.toml")    # doctest: +SKIP
>>> table = sweep.run(spec, workers=2)                          # a pyarrow.Table

`run` keeps the table in memory; `flightopt sweep` writes it chunk by chunk to a Parquet
folder and resumes an interrupted sweep (see the README).
"""

from __future__ import annotations

import pyarrow as pa

from .chunk import run_chunk, table_schema
from .executors import execute
from .plan import Chunk, chunk_points, chunks, code_fingerprint, probe, sweep_hash
from .spec import Axis, SweepSpec, from_dict, load
from .table import EXTRA_STATUSES

__all__ = [
    "EXTRA_STATUSES",
    "Axis",
    "Chunk",
    "SweepSpec",
    "chunk_points",
    "chunks",
    "code_fingerprint",
    "execute",
    "from_dict",
    "load",
    "probe",
    "run",
    "run_chunk",
    "sweep_hash",
    "table_schema",
]


def run(
    spec: SweepSpec,
    *,
    workers: int = 1,
    scheduler: str | None = None,
    chunk_size: int | None = None,
) -> pa.Table:
    """Solve every point of the sweep; the table sorted by ``point``."""
    if chunk_size is None:
        chunk_size = chunk_points(spec, probe(spec, run_chunk), workers)
    parts = [
        t for _, t in execute(spec, chunks(spec, chunk_size), workers=workers, scheduler=scheduler)
    ]
    table = pa.concat_tables(parts) if parts else table_schema(spec).empty_table()
    return table.sort_by("point")
