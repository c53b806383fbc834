"""The interactive evasion figure: the paths around the sensor, the speed law, and F(z)
with its root."""

from __future__ import annotations

import plotly.graph_objects as go

from ..evasion_data import constant_speed_law, f_curve, spirals
from ._common import LINE_COLOR, grid


def evasion_figure(result, problem, title: str = "") -> go.Figure:
    traj = result.trajectory
    curve = f_curve(result, problem)
    titles = ["paths around the sensor", "speed law (m/s)"]
    if curve is not None:
        titles.append("F(z) and its root (Lemma 3)")
    head = title or f"evasion ({result.method}): {result.status.value}"
    fig = grid(1, len(titles), titles, head, 480)
    for c, x, y in spirals(problem):
        fig.add_trace(
            go.Scatter(
                x=x,
                y=y,
                mode="lines",
                line={"width": 1.5},
                opacity=0.7,
                name=f"spiral k = {c['k']}, R = {c['risk']:.4g}",
            ),
            row=1,
            col=1,
        )
    fig.add_trace(
        go.Scatter(
            x=traj["x"],
            y=traj["y"],
            mode="lines",
            line={"color": "black", "width": 3},
            name="path found",
        ),
        row=1,
        col=1,
    )
    fig.add_trace(
        go.Scatter(
            x=[problem.sensor.x, problem.start.x, problem.target.x],
            y=[problem.sensor.y, problem.start.y, problem.target.y],
            mode="markers+text",
            text=["sensor", "A", "B"],
            textposition="top center",
            marker={"symbol": ["star", "circle", "circle"], "size": 12, "color": "#d62728"},
            name="sensor, A, B",
        ),
        row=1,
        col=1,
    )
    fig.update_yaxes(scaleanchor="x", scaleratio=1, row=1, col=1)
    law = constant_speed_law(result)
    if law is not None:
        fig.add_trace(
            go.Scatter(x=law[0], y=law[1], mode="lines", line={"color": LINE_COLOR}, name="speed"),
            row=1,
            col=2,
        )
    fig.update_xaxes(title_text="t (s)", row=1, col=2)
    if curve is not None:
        z_deg, values, root, at_root = curve
        fig.add_trace(go.Scatter(x=z_deg, y=values, mode="lines", name="F(z)"), row=1, col=3)
        fig.add_trace(
            go.Scatter(
                x=[root], y=[at_root], mode="markers", marker={"color": "red"}, name="root z"
            ),
            row=1,
            col=3,
        )
        fig.update_xaxes(title_text="z (deg)", row=1, col=3)
    fig.update_layout(hovermode="closest")
    return fig
