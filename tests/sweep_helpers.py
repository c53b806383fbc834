"""Shared helpers of the sweep tests: writing sweep files next to their base scenario."""

from __future__ import annotations

import shutil
from pathlib import Path

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def write_sweep(folder: Path, text: str, base: str = "soft_landing_resl_variable.toml") -> Path:
    """A sweep file in `folder` whose base scenario (from examples/) is copied there."""
    shutil.copy(EXAMPLES / base, folder / base)
    path = folder / "sweep.toml"
    path.write_text(f'base = "{base}"\n{text}', encoding="utf-8")
    return path


def same_rows(a, b, ignore=("solve_time",)) -> bool:
    """Whether two sweep tables hold the same rows (NaN equal to NaN), in order."""
    import math

    rows_a = a.drop_columns(list(ignore)).to_pylist()
    rows_b = b.drop_columns(list(ignore)).to_pylist()

    def same(x, y):
        return x == y or (
            isinstance(x, float) and isinstance(y, float) and math.isnan(x) and math.isnan(y)
        )

    return len(rows_a) == len(rows_b) and all(
        ra.keys() == rb.keys() and all(same(ra[k], rb[k]) for k in ra)
        for ra, rb in zip(rows_a, rows_b, strict=True)
    )
