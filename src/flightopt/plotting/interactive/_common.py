"""What every interactive figure shares: the look, and the marked instants."""

from __future__ import annotations

from collections.abc import Mapping

import plotly.graph_objects as go
from plotly.subplots import make_subplots

EVENT_COLOR = "#d62728"
LINE_COLOR = "#1f77b4"


def grid(rows: int, cols: int, titles: list[str], title: str, height_per_row: int = 260):
    """A `rows` × `cols` grid of panels with one style for every report figure."""
    fig = make_subplots(rows=rows, cols=cols, subplot_titles=titles, shared_xaxes=False)
    fig.update_layout(
        title={"text": title, "font": {"size": 14}},
        template="plotly_white",
        height=height_per_row * rows + 90,
        margin={"l": 60, "r": 20, "t": 70, "b": 50},
        hovermode="x unified",
        legend={"font": {"size": 10}},
    )
    return fig


def mark_events(fig: go.Figure, events: Mapping[str, float], panels: int, cols: int) -> None:
    """A dashed vertical line at every named instant (the switch, the arc ends) in each
    of the first `panels` panels, named in the hover text."""
    for name, when in events.items():
        for i in range(panels):
            fig.add_vline(
                x=when,
                row=i // cols + 1,
                col=i % cols + 1,
                line={"color": EVENT_COLOR, "dash": "dash", "width": 1},
                name=name,
            )
    if events:
        spans = ", ".join(f"{k} = {v:.6g}" for k, v in events.items())
        fig.update_layout(title_text=f"{fig.layout.title.text}<br><sup>dashed: {spans}</sup>")
