"""A result's figures for a report: the interactive one and the static one of the same
data, built by `flightopt.plotting`."""

from __future__ import annotations

from dataclasses import dataclass

from markupsafe import Markup

from ..result import Result
from .html import interactive_html, png_data_uri


@dataclass(frozen=True)
class FigureBlock:
    """One figure in a page: an anchor, a caption, the plotly <div> shown on screen and
    the PNG printed instead."""

    anchor: str
    caption: str
    interactive: Markup | None
    png: str | None


def result_figures(
    result: Result, problem, title: str, anchor: str, *, isochrones: bool = False
) -> list[FigureBlock]:
    """The trajectory figure of `result` (none without a trajectory), with `isochrones`
    the Zermelo figure again with the fronts of the extremal field (a static image: the
    interactive figure does not draw them), and the chart of its verification."""
    from ..plotting import figure, figure_kind
    from ..plotting.interactive import interactive_figure, verification_figure

    blocks = []
    if result.trajectory is not None:
        zermelo = figure_kind(result, problem) == "zermelo"
        # the interactive Zermelo figure is planar: a route on the sphere gets its map only
        planar = not (zermelo and "lat" in result.trajectory.states)
        blocks.append(
            FigureBlock(
                anchor,
                title,
                interactive_html(interactive_figure(result, problem, title), f"{anchor}-plot")
                if planar
                else None,
                png_data_uri(figure(result, problem, title)),
            )
        )
        if isochrones and zermelo:
            blocks.append(
                static_block(
                    figure(result, problem, title, isochrones=True),
                    f"{anchor}-isochrones",
                    "isochrones: the fronts of the extremals from the start at t = k·T/8; "
                    "the minimum-time route meets each front at that time, the last one at "
                    "the target",
                )
            )
    if result.verification is not None and result.verification.errors:
        blocks.append(
            FigureBlock(
                f"{anchor}-verification",
                "each re-simulated miss against its tolerance (logarithmic axis)",
                interactive_html(
                    verification_figure(result.verification), f"{anchor}-verification-plot"
                ),
                None,  # the verification table beside it prints the same numbers
            )
        )
    return blocks


def static_block(fig, anchor: str, caption: str) -> FigureBlock:
    """A matplotlib figure alone (a sweep's map): the PNG on screen and in print."""
    return FigureBlock(anchor, caption, None, png_data_uri(fig))
