"""Figures (the only package that imports matplotlib). Functions return Figures; the
caller saves them. The Agg canvas is used, so no display is needed."""

from __future__ import annotations

from matplotlib.figure import Figure

from ..result import Result
from .evasion import evasion_figure, region_figure
from .kind import draw, figure_kind
from .landing import landing_figure
from .trajectory import trajectory_figure
from .zermelo import zermelo_figure


def figure(result: Result, problem, title: str = "") -> Figure:
    """The standard figure for `result` of `problem`, whatever its kind: a collocation
    answer shows its states, controls, costates and switching functions."""
    return draw(
        result,
        problem,
        title,
        evasion=evasion_figure,
        landing=landing_figure,
        zermelo=zermelo_figure,
        trajectory=trajectory_figure,
    )


__all__ = [
    "evasion_figure",
    "figure",
    "figure_kind",
    "landing_figure",
    "region_figure",
    "trajectory_figure",
    "zermelo_figure",
]
