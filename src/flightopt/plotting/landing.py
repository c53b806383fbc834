"""The soft-landing figure: altitude, velocity, mass and thrust against time."""

from __future__ import annotations

from matplotlib.figure import Figure

from ..result import Result

PANELS = (
    ("altitude", "altitude y (m)"),
    ("velocity", "velocity ẏ (m/s)"),
    ("mass", "mass m (kg)"),
    ("thrust", "thrust u·k (N)"),
)


def landing_figure(result: Result, title: str = "") -> Figure:
    """Four panels against time with the switch time marked; needs `result.trajectory`."""
    traj = result.trajectory
    if traj is None:
        raise ValueError(
            "this result has no trajectory to plot (status "
            f"{result.status.value}: {result.message})"
        )
    fig = Figure(figsize=(9, 6.5), layout="constrained")
    axes = fig.subplots(2, 2, sharex=True).ravel()
    t_switch = traj.events.get("switch")
    for ax, (name, label) in zip(axes, PANELS, strict=True):
        ax.plot(traj.t, traj[name], color="C0", lw=1.6)
        if t_switch is not None:
            ax.axvline(t_switch, color="C3", ls="--", lw=1, label=f"switch t* = {t_switch:.4f} s")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    for ax in axes[2:]:
        ax.set_xlabel("time t (s)")
    axes[0].legend(loc="upper right", fontsize=8)
    q = result.quantities
    head = title or f"{result.problem} ({result.method})"
    if "final_time" in q:
        head += f"\nT = {q['final_time']:.4f} s, propellant used {q['propellant_used']:.4g} kg"
    fig.suptitle(head, fontsize=10)
    return fig
