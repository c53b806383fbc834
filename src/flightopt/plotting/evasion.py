"""The existence region of seed 003's constant-speed problem (paper Figs. 14 and 15)."""

from __future__ import annotations

import math

import numpy as np
from matplotlib.figure import Figure

from .evasion_data import constant_speed_law, f_curve, spirals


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


def evasion_figure(result, problem, title: str = "") -> Figure:
    """The path(s) around the sensor (every winding's logarithmic spiral, thinner for a
    larger projection, like the paper's Fig. 6, and the path found, thick), the speed
    law, and for the constant-speed general case F(z) with its root (like Fig. 8)."""
    traj = result.trajectory
    curve = f_curve(result, problem)
    fig = Figure(figsize=(13 if curve else 9.5, 4.8), layout="constrained")
    axes = fig.subplots(1, 3 if curve else 2)
    plane, speed = axes[0], axes[1]
    sx, sy = problem.sensor.x, problem.sensor.y
    (xa, ya), (xb, yb) = (problem.start.x, problem.start.y), (problem.target.x, problem.target.y)
    windings = spirals(problem)
    largest = max((c["projection"] for c, _, _ in windings), default=0.0) or 1.0
    for c, x, y in windings:
        plane.plot(
            x,
            y,
            lw=0.6 + 2.4 * (1 - c["projection"] / largest),
            alpha=0.6,
            label=f"spiral k = {c['k']}, R = {c['risk']:.4g}",
        )
    if traj is not None:
        plane.plot(traj["x"], traj["y"], color="k", lw=2.5, label="path found")
    plane.plot([sx], [sy], "r*", ms=12, label="sensor")
    plane.plot([xa, xb], [ya, yb], "ko")
    plane.annotate("A", (xa, ya)), plane.annotate("B", (xb, yb))
    plane.set_aspect("equal", adjustable="datalim")
    plane.legend(fontsize=7, loc="best")
    plane.set_title("paths around the sensor", fontsize=9)
    law = constant_speed_law(result)
    if law is not None:
        speed.plot(*law, lw=1.6)
    speed.set_xlabel("t (s)")
    speed.set_ylabel("speed (m/s)")
    speed.set_title("speed law", fontsize=9)
    speed.grid(alpha=0.3)
    if curve is not None:
        ax = axes[2]
        z_deg, values, root, at_root = curve
        ax.plot(z_deg, values, lw=1.5, label="F(z)")
        ax.plot([root], [at_root], "ro", label="root")
        ax.set_xlabel("z (deg)")
        ax.set_title("F(z) and its root (Lemma 3)", fontsize=9)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle(title or f"evasion ({result.method}): {result.status.value}", fontsize=10)
    return fig
