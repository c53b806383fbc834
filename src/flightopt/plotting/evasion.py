"""The existence region of seed 003's constant-speed problem (paper Figs. 14 and 15)."""

from __future__ import annotations

import math

import numpy as np
from matplotlib.figure import Figure


def region_figure(nu: float, ratio, dphi, exists, title: str = "") -> Figure:
    """The region where a constant-speed path of least risk exists, for the normalised
    end points (r_B/r_A, φ_B − φ_A) of the grid `ratio` × `dphi` (`exists`: boolean,
    shape (len(dphi), len(ratio))): in normalised polar coordinates and in the plane
    (A at (1, 0), the sensor at the origin)."""
    fig = Figure(figsize=(11, 4.8), layout="constrained")
    polar, plane = fig.subplots(1, 2)
    R, P = np.meshgrid(ratio, dphi)
    polar.contourf(R, P, exists.astype(float), levels=[-0.5, 0.5, 1.5], colors=["0.9", "C0"])
    polar.set_xlabel("r_B / r_A")
    polar.set_ylabel("φ_B − φ_A (rad)")
    polar.set_title("normalised polar coordinates (Fig. 14)", fontsize=9)
    plane.contourf(
        R * np.cos(P),
        R * np.sin(P),
        exists.astype(float),
        levels=[-0.5, 0.5, 1.5],
        colors=["0.9", "C0"],
    )
    plane.plot([0], [0], "k*", ms=10, label="sensor")
    plane.plot([1], [0], "ko", label="A")
    plane.set_aspect("equal")
    plane.set_xlabel("x / r_A")
    plane.set_ylabel("y / r_A")
    plane.set_title("the plane (Fig. 15); blue: a path exists", fontsize=9)
    plane.legend(fontsize=8, loc="lower right")
    fig.suptitle(title or f"existence region, ν = {math.degrees(nu):g}°", fontsize=10)
    return fig
