"""Interactive figures (plotly): the same data as the static matplotlib figures, to zoom
and hover in an HTML report. Functions return `plotly.graph_objects.Figure`s; the
reporting layer embeds them (plotly.js once per file)."""

from __future__ import annotations

from ...result import Result
from ..kind import figure_kind
from .evasion import evasion_figure
from .landing import landing_figure
from .trajectory import trajectory_figure
from .verification import verification_figure
from .zermelo import zermelo_figure


def interactive_figure(result: Result, problem=None, title: str = ""):
    """The interactive figure of `result`, chosen like the static one (`figure_kind`);
    None when the result has no trajectory to draw."""
    if result.trajectory is None:
        return None
    kind = figure_kind(result, problem)
    if kind == "evasion":
        return evasion_figure(result, problem, title)
    if kind == "soft-landing":
        return landing_figure(result, title)
    if kind == "zermelo":
        return zermelo_figure(result, problem, title)
    return trajectory_figure(result, title)


__all__ = [
    "evasion_figure",
    "interactive_figure",
    "landing_figure",
    "trajectory_figure",
    "verification_figure",
    "zermelo_figure",
]
