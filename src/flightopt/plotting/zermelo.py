"""The Zermelo figure: the path over the wind field, and the heading along it."""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

from ..result import Result
from .zermelo_data import wind_grid


def zermelo_figure(result: Result, problem, title: str = "") -> Figure:
    """Left: the path over wind arrows, start and target marked; right: heading β(t)."""
    traj = result.trajectory
    if traj is None:
        raise ValueError(f"this result has no path to plot ({result.message})")
    x, y = traj["x"], traj["y"]
    fig = Figure(figsize=(11, 5), layout="constrained")
    ax, ax_h = fig.subplots(1, 2, width_ratios=(1.3, 1))
    grid = wind_grid(result, problem)
    if grid is not None:
        ax.quiver(*grid, color="0.6", width=0.002, label="wind at t = 0")
    ax.plot(x, y, color="C0", lw=2, label="minimum-time path")
    ax.plot(problem.start.x, problem.start.y, "o", color="C2", ms=8, label="start")
    ax.plot(problem.target.x, problem.target.y, "*", color="C3", ms=12, label="target")
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.legend(loc="best", fontsize=8)
    ax.grid(alpha=0.3)
    ax_h.plot(traj.t, np.degrees(traj["heading"]), color="C0")
    ax_h.set_xlabel("time t (s)")
    ax_h.set_ylabel("heading β (deg)")
    ax_h.grid(alpha=0.3)
    head = title or f"{result.problem} ({result.method})"
    if "final_time" in result.quantities:
        head += f"\nT = {result.quantities['final_time']:.8g} s"
    fig.suptitle(head, fontsize=10)
    return fig
