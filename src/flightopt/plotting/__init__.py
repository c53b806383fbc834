"""Figures (the only package that imports matplotlib). Functions return Figures; the
caller saves them. The Agg canvas is used, so no display is needed."""

from __future__ import annotations

from matplotlib.figure import Figure

from ..result import Result
from .evasion import evasion_figure, region_figure
from .landing import landing_figure
from .trajectory import trajectory_figure
from .zermelo import zermelo_figure


def figure(result: Result, problem, title: str = "") -> Figure:
    """The standard figure for `result` of `problem`, whatever its kind: a collocation
    answer shows its states, controls, costates and switching functions."""
    if result.solution is not None:
        return trajectory_figure(result, title)
    if result.problem == "evasion":
        return evasion_figure(result, problem, title)
    if result.problem == "soft-landing":
        return landing_figure(result, title)
    if result.problem == "zermelo":
        return zermelo_figure(result, problem, title)
    return trajectory_figure(result, title)


__all__ = [
    "evasion_figure",
    "figure",
    "landing_figure",
    "region_figure",
    "trajectory_figure",
    "zermelo_figure",
]
