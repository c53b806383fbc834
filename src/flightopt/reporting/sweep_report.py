"""The HTML report of a parameter sweep: its status counts, its table of rows and its
maps. Only the page: the sweep itself (and what goes in the rows and maps) is
`flightopt.sweep`'s; the CLI calls this with what it computed."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

from .figures import static_block
from .html import render


def sweep_report(
    title: str,
    rows: Sequence[Mapping[str, Any]],
    counts: Mapping[str, int],
    figures: Sequence[tuple[str, Any]] = (),
    max_rows: int = 2000,
    total_rows: int | None = None,
) -> str:
    """One self-contained HTML page: `counts` (status → number of scenarios), the first
    `max_rows` of `rows` (one mapping per scenario, the same keys in each) and
    `figures`, (caption, matplotlib Figure) pairs such as the maps of `sweep-plot`.
    `total_rows` is the table's length when `rows` holds only its beginning."""
    columns = list(dict.fromkeys(k for r in rows[:max_rows] for k in r))
    return render(
        "sweep.html.j2",
        interactive=False,  # static maps only: no need for plotly.js
        title=title,
        counts=dict(counts),
        total=sum(counts.values()),
        columns=columns,
        rows=[[r.get(c) for c in columns] for r in rows[:max_rows]],
        omitted=max(
            0, (len(rows) if total_rows is None else total_rows) - min(len(rows), max_rows)
        ),
        figures=[
            static_block(fig, f"map-{i}", caption) for i, (caption, fig) in enumerate(figures)
        ],
    )
