"""Figures (the only package that imports matplotlib). Functions return Figures; the
caller saves them. The Agg canvas is used, so no display is needed."""

from __future__ import annotations

from matplotlib.figure import Figure

from ..result import Result
from .landing import landing_figure
from .zermelo import zermelo_figure


def figure(result: Result, problem, title: str = "") -> Figure:
    """The standard figure for `result` of `problem`, whatever its kind."""
    if result.problem == "soft-landing":
        return landing_figure(result, title)
    if result.problem == "zermelo":
        return zermelo_figure(result, problem, title)
    raise ValueError(f"no figure is defined for {result.problem} results")


__all__ = ["figure", "landing_figure", "zermelo_figure"]
