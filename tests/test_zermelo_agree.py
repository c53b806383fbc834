"""Zermelo: the closed form (linear shear) and the indirect shooting agree (issue 3:
1e-8 in T on a grid of start points), and both answers pass the re-simulation."""

from __future__ import annotations

import itertools

import pytest

import flightopt
from flightopt.models.wind import LinearShear
from flightopt.problems.zermelo import Point, Zermelo

STARTS = [(x, y) for x, y in itertools.product((-3.5, -1.0, 1.5, 4.0), (-2.5, -0.5, 1.0, 2.5))]


@pytest.mark.parametrize("target", [(0.0, 0.0), (0.5, 0.8)])
@pytest.mark.parametrize("start", STARTS, ids=str)
def test_closed_form_and_shooting_agree(start, target):
    problem = Zermelo(1.0, LinearShear(1.0), Point(*start), Point(*target))
    exact = flightopt.solve(problem, method="closed-form")
    numeric = flightopt.solve(problem, method="shooting")
    assert exact.success and numeric.success, (exact.message, numeric.message)
    assert abs(exact["final_time"] - numeric["final_time"]) <= 1e-8
    assert exact.verification.errors["miss_distance"] < 1e-6
    assert numeric.verification.errors["miss_distance"] < 1e-6


def test_auto_uses_the_closed_form_for_the_shear_only():
    shear = Zermelo(1.0, LinearShear(1.0), Point(3.5, -1.8), Point(0.0, 0.0))
    assert flightopt.solve(shear).method == "closed-form"
    from flightopt.models.wind import Uniform

    uniform = Zermelo(1.0, Uniform(0.2, 0.0), Point(3.5, -1.8), Point(0.0, 0.0))
    assert flightopt.solve(uniform).method == "shooting"
    with pytest.raises(flightopt.UnknownMethodError, match="linear shear wind only"):
        flightopt.solve(uniform, method="closed-form")
