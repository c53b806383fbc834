"""The verification at a glance: every re-simulated miss against its tolerance."""

from __future__ import annotations

import math

import plotly.graph_objects as go

from ...result import Verification

FLOOR = 1e-17
"""A miss of exactly 0 is drawn at this height (a logarithmic axis has no 0)."""


def verification_figure(verification: Verification) -> go.Figure:
    """Bars of each error and its tolerance on a logarithmic axis: a passed check has
    its error bar below its tolerance bar."""
    names = list(verification.errors)
    errors = [float(verification.errors[n]) for n in names]
    tolerances = [float(verification.tolerances.get(n, math.nan)) for n in names]
    fig = go.Figure(
        [
            go.Bar(
                x=names,
                y=[max(e, FLOOR) if math.isfinite(e) else None for e in errors],
                name="error",
                customdata=errors,
                hovertemplate="%{x}: error %{customdata:.3g}<extra></extra>",
            ),
            go.Bar(x=names, y=tolerances, name="tolerance", marker={"color": "#bbbbbb"}),
        ]
    )
    fig.update_layout(
        title={"text": f"verification ({verification.method})", "font": {"size": 14}},
        template="plotly_white",
        barmode="group",
        yaxis={"type": "log", "title": "SI units"},
        height=360,
        margin={"l": 60, "r": 20, "t": 60, "b": 120},
    )
    return fig
