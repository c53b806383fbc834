"""Published Zermelo cases (MODELS.md §4) with their printed values."""

from __future__ import annotations

from ..models.wind import LinearShear
from ..models.wind_expression import Expression
from ._reference import PublishedCase, Reference
from .zermelo import Point, Zermelo

BETTS = "Betts 2010, Example 10.148"
PROPT = "TOMLAB/PROPT zermeloOne (Bryson & Ho)"
_MESH = "Betts' value comes from a direct collocation on a finite mesh"

CASES: tuple[PublishedCase, ...] = (
    PublishedCase(
        "betts2010_ex10_148",
        "linear shear u = −y (V = 1): from (3.5, −1.8) to the origin",
        Zermelo(1.0, LinearShear(1.0), Point(3.5, -1.8), Point(0.0, 0.0)),
        (
            Reference(BETTS, "final_time", 5.26493205, 8, approximate=_MESH),
            Reference(BETTS, "initial_heading_deg", 105.51, 2),
            Reference(BETTS, "final_heading_deg", 238.96, 2),
        ),
        "zermelo_betts.toml",
    ),
    PublishedCase(
        "propt_zermelo_one",
        "current w = exp(−x² − y² + 0.25) about the origin: from (−2, 0) to (0.5, −1.6)",
        Zermelo(
            1.0,
            Expression("y * exp(-x**2 - y**2 + 0.25)", "-x * exp(-x**2 - y**2 + 0.25)"),
            Point(-2.0, 0.0),
            Point(0.5, -1.6),
        ),
        (
            Reference(
                PROPT,
                "final_time",
                3.682008,
                6,
                corrected=3.519740,
                erratum="the printed time is a local extremum, not the minimum: a path "
                "that sets out at 7.17° instead of 294.70° arrives sooner",
            ),
        ),
        "zermelo_bryson_ho.toml",
    ),
)
