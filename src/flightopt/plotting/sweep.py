"""The map of a sweep: a heat map of one result over two swept keys, with contours, the
points that have no verified answer shaded, and the status counts."""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure
from matplotlib.patches import Patch


def sweep_figure(m, title: str = "") -> Figure:
    """`m` is a `flightopt.sweep.maps.SweepMap`."""
    fig = Figure(figsize=(7.5, 5.5), layout="constrained")
    ax = fig.add_subplot()
    x, y, z = m.x, m.y, m.z
    if x.size > 1 and y.size > 1:
        mesh = ax.pcolormesh(x, y, np.ma.masked_invalid(z), shading="nearest", cmap="viridis")
        fig.colorbar(mesh, ax=ax, label=m.z_name)
        finite = np.isfinite(z)
        if finite.sum() > 3 and np.nanmax(z) > np.nanmin(z) and min(x.size, y.size) >= 3:
            lines = ax.contour(x, y, z, levels=8, colors="white", linewidths=0.7)
            ax.clabel(lines, fontsize=7, fmt="%.3g")
        unsolved = np.where(m.solved, np.nan, 1.0)
        ax.pcolormesh(
            x,
            y,
            np.ma.masked_invalid(unsolved),
            shading="nearest",
            cmap="Greys",
            vmin=0,
            vmax=2.5,
            alpha=0.6,
        )
    else:  # one row or column: a line plot is the honest picture
        line_x, line_z = (x, z[0]) if y.size == 1 else (y, z[:, 0])
        ax.plot(line_x, line_z, "o-")
        ax.set_ylabel(m.z_name)
    ax.set_xlabel(m.x_name)
    if y.size > 1:
        ax.set_ylabel(m.y_name)
    counts = ", ".join(f"{k} {v}" for k, v in m.counts.items())
    fixed = ", ".join(f"{k} = {v}" for k, v in m.where.items())
    ax.set_title("\n".join(s for s in (title, fixed, counts) if s), fontsize=9)
    if not m.solved.all():
        ax.legend(handles=[Patch(color="0.6", label="no verified answer")], loc="best", fontsize=8)
    return fig
