"""Figures (the only package that imports matplotlib). Functions return Figures; the
caller saves them. The Agg canvas is used, so no display is needed."""

from __future__ import annotations

from matplotlib.figure import Figure

from ..result import Result
from .landing import landing_figure

FIGURES = {"soft-landing": landing_figure}
"""The figure of each problem kind's result."""


def figure(result: Result, title: str = "") -> Figure:
    """The standard figure for `result`, whatever its problem kind."""
    try:
        draw = FIGURES[result.problem]
    except KeyError:
        raise ValueError(f"no figure is defined for {result.problem} results") from None
    return draw(result, title)


__all__ = ["figure", "landing_figure"]
