"""The HTML machinery every report shares: the jinja2 templates shipped in
`templates/`, plotly.js embedded once per file, and figures turned into HTML."""

from __future__ import annotations

import base64
import io
import math
from functools import cache
from typing import Any

import jinja2
from markupsafe import Markup

from .._version import __version__

PLOTLY_CONFIG = {"displaylogo": False, "responsive": True}
"""No plotly logo link in the mode bar: the report links nowhere."""


def number(value: Any) -> str:
    """A number as a report shows it: ten significant digits (the published values
    have up to ten), "—" for a missing one."""
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return "—"
    if isinstance(value, bool):
        return str(value).lower()
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        return f"{value:.10g}"
    return str(value)


def exact(value: Any) -> str:
    """The number exactly (shortest repr that reads back equal), for data attributes."""
    return "" if value is None else repr(float(value))


@cache
def environment() -> jinja2.Environment:
    env = jinja2.Environment(
        loader=jinja2.PackageLoader("flightopt.reporting", "templates"),
        autoescape=True,
        undefined=jinja2.StrictUndefined,
        trim_blocks=True,
        lstrip_blocks=True,
    )
    env.filters["num"] = number
    env.filters["exact"] = exact
    env.globals["version"] = __version__
    return env


def render(template: str, *, interactive: bool = True, **context: Any) -> str:
    """One page from `templates/<template>`, with plotly.js inlined in its <head> when it
    has `interactive` figures."""
    js = plotly_js() if interactive else Markup("")
    return environment().get_template(template).render(plotly_js=js, **context)


@cache
def plotly_js() -> Markup:
    """plotly.js itself (about 4.6 MB), to embed in the page: no CDN, works offline."""
    from plotly.offline import get_plotlyjs

    # Trusted as markup: plotly's own bundle, not user input.
    return Markup(get_plotlyjs())


def interactive_html(fig, div_id: str) -> Markup:
    """A plotly figure as a <div> and the script that draws it (plotly.js not included:
    the page has it once)."""
    html = fig.to_html(full_html=False, include_plotlyjs=False, div_id=div_id, config=PLOTLY_CONFIG)
    # Trusted as markup: plotly writes it and escapes the data inside (JSON, "</" too).
    return Markup(html)


def png_data_uri(fig, dpi: int = 100) -> str:
    """A matplotlib figure as a base64 PNG `data:` URI, to embed in an <img>."""
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=dpi)
    return "data:image/png;base64," + base64.b64encode(buffer.getvalue()).decode("ascii")
