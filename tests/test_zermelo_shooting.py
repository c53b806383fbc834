"""Zermelo by indirect shooting (issue 3): published values and physics checks."""

from __future__ import annotations

import math

import pytest

import flightopt
from flightopt.models.wind import LinearShear, RankineVortex, Uniform
from flightopt.problems.zermelo import Point, Zermelo


def _problem(wind, start, target=(0.0, 0.0), airspeed=1.0):
    return Zermelo(airspeed, wind, Point(*start), Point(*target))


def test_betts_example_10_148_by_shooting():
    """Betts, Practical Methods for Optimal Control, Ex. 10.148: T = 5.26493205, printed
    from a collocation solution; the extremal gives 5.2649320659 (MODELS.md §4), so the
    printed value agrees to 7 decimals, not 8."""
    result = flightopt.solve(_problem(LinearShear(1.0), (3.5, -1.8)), method="shooting")
    assert result.success, result.message
    assert result["final_time"] == pytest.approx(5.2649320659, abs=1e-10)
    assert abs(result["final_time"] - 5.26493205) < 0.5e-7
    assert round(result["initial_heading_deg"], 2) == 105.51
    assert round(result["final_heading_deg"], 2) == 238.96
    assert result.verification.errors["miss_distance"] < 1e-6


def test_uniform_wind_gives_the_straight_line_time():
    """In a uniform wind w the ground velocity is constant: |V e + w| = d/T along the line
    to the target, so T solves |d/T·ê − w| = V."""
    wind, start = Uniform(0.3, 0.1), (2.0, 1.0)
    result = flightopt.solve(_problem(wind, start))
    d = math.hypot(*start)
    ex, ey = -start[0] / d, -start[1] / d
    # (d/T)² − 2(d/T)(ê·w) + |w|² = V²  → ground speed s = ê·w + sqrt((ê·w)² − |w|² + V²)
    ew = ex * 0.3 + ey * 0.1
    speed = ew + math.sqrt(ew**2 - (0.3**2 + 0.1**2) + 1.0)
    assert result.success
    assert result["final_time"] == pytest.approx(d / speed, rel=1e-10)
    assert result["initial_heading_deg"] == pytest.approx(result["final_heading_deg"])


def test_seed_symmetry_for_a_start_on_the_axis():
    """Seed 000 eqs. 10–16: from y = 0 the path is symmetric, β_e = −β_s and
    T = (2h/V)·tan β_e (h = V/rate)."""
    result = flightopt.solve(_problem(LinearShear(0.5), (3.0, 0.0)))
    assert result.success
    bs, be = (math.radians(result[k]) for k in ("initial_heading_deg", "final_heading_deg"))
    assert math.cos(bs + be) == pytest.approx(1.0, abs=1e-9)  # β_e ≡ −β_s
    h = 1.0 / 0.5
    assert result["final_time"] == pytest.approx(2 * h * math.tan(be), rel=1e-9)


def test_strong_head_wind_is_infeasible():
    # From x = −3 to the target at 0 against a wind towards −x at twice the airspeed:
    # no heading makes progress towards the target.
    result = flightopt.solve(_problem(Uniform(-2.0, 0.0), (-3.0, 0.0)))
    assert result.status is flightopt.Status.INFEASIBLE
    assert "no extremal" in result.message


def test_rankine_vortex_path_is_verified():
    result = flightopt.solve(_problem(RankineVortex(1.0, 0.5, 2.0, 0.5), (3.0, -1.0)))
    assert result.success, result.message
    assert result.verification.errors["miss_distance"] < 1e-6
    assert result.stats["extremals"] >= 1
