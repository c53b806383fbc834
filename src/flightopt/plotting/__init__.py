"""Figures (the only package that imports matplotlib). Functions return Figures; the
caller saves them. The Agg canvas is used, so no display is needed."""

from .landing import landing_figure

__all__ = ["landing_figure"]
