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


def test_propt_zermelo_one_printed_time_is_a_local_extremum():
    """TOMLAB/PROPT zermeloOne (Bryson & Ho's current w = exp(−x² − y² + 0.25)) prints
    t_f = 3.682008 from a 40-point collocation. The extremal through that time exists
    (agrees to all 6 printed decimals), but a path setting out at 7.17° instead of
    294.70° arrives in 3.5197397 s; both are flown by the re-simulation."""
    from flightopt.problems.zermelo_cases import CASES
    from flightopt.solvers.shooting.zermelo import extremals

    case = next(c for c in CASES if c.id == "propt_zermelo_one")
    times = [T for T, _ in extremals(case.problem)]
    assert any(abs(T - 3.682008) <= 0.5e-6 for T in times)
    result = flightopt.solve(case.problem)
    assert result.success
    assert result["final_time"] == pytest.approx(3.5197397, abs=1e-7)
    assert result["final_time"] == min(times)
    assert round(result["initial_heading_deg"], 2) == 7.17


def test_gridded_field_gives_the_answer_of_the_field_it_samples():
    """examples/wind_grid_vortex.nc samples u = −y/(1 + r²), v = x/(1 + r²) at 0.2 m
    spacing (velocity interpolation error ≤ 1.3e-4 m/s); the minimum times differ by
    2e-6 s (measured), held here to 1e-5 s."""
    import dataclasses
    from pathlib import Path

    from flightopt.io.scenario import load
    from flightopt.models.wind_expression import Expression

    path = Path(__file__).resolve().parents[1] / "examples" / "zermelo_vortex_grid.toml"
    gridded = load(path).problem
    analytic = dataclasses.replace(
        gridded, wind=Expression("-y / (1 + x**2 + y**2)", "x / (1 + x**2 + y**2)")
    )
    a, b = flightopt.solve(gridded), flightopt.solve(analytic)
    assert a.success and b.success
    assert abs(a["final_time"] - b["final_time"]) < 1e-5


def test_target_outside_the_grid_is_infeasible():
    import dataclasses
    from pathlib import Path

    from flightopt.io.scenario import load

    path = Path(__file__).resolve().parents[1] / "examples" / "zermelo_vortex_grid.toml"
    problem = dataclasses.replace(load(path).problem, target=Point(9.0, 0.0))
    result = flightopt.solve(problem)
    assert result.status is flightopt.Status.INFEASIBLE
    assert "outside the wind grid" in result.message


@pytest.mark.parametrize(
    "wind, message",
    [
        (
            'model = "tornado"',
            'wind.model: unknown; one of "uniform", "linear-shear", '
            '"rankine-vortex", "expression", "grid", "solid-body-rotation" (got \'tornado\')',
        ),
        ('model = "expression"\nu = "z * x"', "wind.u: unknown name 'z'"),
        ('model = "expression"\nu = "x +"', "wind.u: "),
        ('model = "grid"\nfile = "nowhere.nc"', "wind.file: no such file"),
        ('model = "linear-shear"', "wind.rate: required (1/s)"),
        (
            'model = "rankine-vortex"\ncirculation = 1.0\ncore_radius = -1.0',
            "wind.core_radius: must be > 0 (got -1.0)",
        ),
    ],
)
def test_bad_wind_definitions_are_clear_errors(wind, message):
    from flightopt.errors import InvalidInputError
    from flightopt.io.scenario import loads

    text = (
        f'problem = "zermelo"\n[vehicle]\nairspeed = 1.0\n[wind]\n{wind}\n'
        "[start]\nx = 1.0\ny = 0.0\n[target]\nx = 0.0\ny = 0.0\n"
    )
    with pytest.raises(InvalidInputError) as info:
        loads(text)
    assert str(info.value).startswith(message)


def test_time_varying_wind():
    """A uniform wind u = −a·t has no gradient, so the optimal heading is constant
    (β̇ = 0); straight at the target on the x axis, x(T) = V T − a T²/2 = d gives
    T = (V − sqrt(V² − 2 a d))/a."""
    from flightopt.models.wind_expression import Expression

    a, d = 0.1, 2.0
    wind = Expression(f"-{a} * t", "0")
    assert wind.time_dependent
    result = flightopt.solve(_problem(wind, (0.0, 0.0), target=(d, 0.0)))
    assert result.success, result.message
    assert result["final_time"] == pytest.approx((1 - math.sqrt(1 - 2 * a * d)) / a, rel=1e-10)
    assert result["initial_heading_deg"] % 360 == pytest.approx(0.0, abs=1e-7)
