"""Problem A of seed 003 (Galyaev, Lysenko, Yakhno 2022, §4): the speed on a given path.

The published admissible ν, the logarithmic spiral (the paper's base solution), Remark 1's
violations against dense sampling, the re-simulation on drawn paths, formula vs table
paths, the CSV reader and the named input errors.
"""

from __future__ import annotations

import dataclasses
import math
import pickle

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from flightopt.errors import FlightoptError, InvalidInputError
from flightopt.io.path_csv import read_path_csv
from flightopt.models import radiation
from flightopt.problems.evasion_path import (
    FormulaPath,
    PolarFormulaPath,
    TablePath,
)
from flightopt.problems.evasion_path_cases import CASES, example_formulas, example_path
from flightopt.result import Status
from flightopt.solvers.closed_form.evasion_path import (
    admissible_nu_deg,
    path_admissible_nu_deg,
    solve_path,
    speed_law,
)
from flightopt.verification.evasion_path import verify_path

RAD = math.radians


def _solve_and_verify(path, nu, duration=10.0, sensor=(0.0, 0.0)):
    result = solve_path(path, nu, duration, sensor)
    assert result.status is Status.UNVERIFIED, result.message
    return result, verify_path(path, nu, duration, sensor, result)


# -- published numbers ---------------------------------------------------------------------


def test_published_intervals_from_the_printed_extremes():
    """β ∈ [1.938°, 125.43°] → ν ∈ (88.062°, 144.57°), next (268.062°, 324.57°)."""
    (a, b), (c, d) = admissible_nu_deg(RAD(1.938), RAD(125.43))
    assert (round(a, 3), round(b, 2), round(c, 3), round(d, 2)) == (88.062, 144.57, 268.062, 324.57)


@pytest.mark.parametrize("case", CASES, ids=lambda c: c.id)
def test_published_case_to_the_printed_digits(case):
    p = case.problem
    result = solve_path(p.path, p.nu, p.duration, p.sensor)
    assert result.status is Status.UNVERIFIED  # ν = 125° (Fig. 5) is admissible
    for ref in case.references:
        assert ref.agrees(result[ref.quantity]), (ref.quantity, result[ref.quantity])
    assert np.array(result.stats["admissible_nu_deg"]) == pytest.approx(
        np.array([[88.062, 144.57], [268.062, 324.57]]), abs=1e-9
    )
    # the interior minimum of β is found by root finding at p = π/5 (construction)
    view = p.path.seen_from(p.sensor)
    assert view.beta_critical_points() == pytest.approx([math.pi / 5], abs=1e-12)
    assert verify_path(p.path, p.nu, p.duration, p.sensor, result).passed


@pytest.mark.parametrize("form, error", [("cartesian", 1e-10), ("table", 1e-4)])
def test_other_forms_of_the_example_give_the_same_intervals(form, error):
    """The Cartesian formulas to rounding; a 200-point table to the spline's accuracy
    (4e-5° at the start, where β_max is), still to the printed digits."""
    case = CASES[0]
    result = solve_path(example_path(form, points=200), case.problem.nu, 10.0)
    exact = solve_path(case.problem.path, case.problem.nu, 10.0)
    for ref in case.references:
        assert ref.agrees(result[ref.quantity])
        assert result[ref.quantity] == pytest.approx(exact[ref.quantity], abs=error)


# -- the logarithmic spiral (β constant) ---------------------------------------------------


def _spiral(a=0.8, b=2.0, polar=False):
    """ρ = ln 50 + a p, φ = b p: a straight line in (ρ, φ), β = atan2(b, a)."""
    if polar:
        return PolarFormulaPath(f"50*exp({a}*p)", f"{b}*p")
    return FormulaPath(f"50*exp({a}*p)*cos({b}*p)", f"50*exp({a}*p)*sin({b}*p)")


@pytest.mark.parametrize("nu_deg", [0.0, 12.0, 45.0, 125.0, -70.0, 200.0])
def test_spiral_keeps_the_spiral_risk_with_constant_pattern(nu_deg):
    a, b, T = 0.8, 2.0, 4.0
    path, nu = _spiral(a, b), RAD(nu_deg)
    result, check = _solve_and_verify(path, nu, T)
    assert check.passed, check.message
    assert result["risk"] == pytest.approx(radiation.spiral_risk(a, b, nu, T), rel=1e-13)
    assert result["risk"] == pytest.approx(result["spiral_risk"], rel=1e-15)
    law = speed_law(path, nu, T)
    p = np.linspace(0.0, 1.0, 11)
    # eq. 3.7 on a line: t(p) = T p; V(p) = |Δw| r(p)/T (ρ̇, φ̇ constant), G constant
    assert law.time(p) == pytest.approx(T * p, abs=1e-13)
    r = np.exp(path.polar(p)[0])
    assert law.speed_at(p) == pytest.approx(math.hypot(a, b) * r / T, rel=1e-12)
    beta = path.beta(p)
    assert beta == pytest.approx(np.full(p.size, math.atan2(b, a)), abs=1e-13)
    t = np.linspace(0.0, T, 7)
    assert law.parameter(t) == pytest.approx(t / T, abs=1e-14)
    assert result["delta_beta_deg"] == pytest.approx(0.0, abs=1e-9)


def test_spiral_along_the_zero_risk_direction():
    """cos(ν + β) ≡ 0: C = 0, any speed keeps R = 0; the constant speed is returned."""
    a, b = 0.8, 2.0
    nu = math.pi / 2 - math.atan2(b, a)
    path = _spiral(a, b)
    result, check = _solve_and_verify(path, nu, 4.0)
    assert result["C"] == pytest.approx(0.0, abs=1e-15)
    assert result["risk"] == pytest.approx(0.0, abs=1e-30)
    assert np.ptp(result.trajectory.controls["speed"]) == 0.0
    assert check.passed, check.message


def test_spiral_polar_and_cartesian_formulas_agree():
    one = solve_path(_spiral(polar=False), RAD(30), 3.0)
    two = solve_path(_spiral(polar=True), RAD(30), 3.0)
    for name in ("risk", "C", "target_angle", "beta_min_deg"):
        assert one[name] == pytest.approx(two[name], rel=1e-13, abs=1e-13)


# -- Remark 1: the violating p-ranges ------------------------------------------------------


def _dense_wrong_sign(path, nu, sigma, n=400_001):
    p = np.linspace(0.0, 1.0, n)
    wrong = sigma * np.cos(nu + path.beta(p)) < 0
    edges = np.flatnonzero(np.diff(wrong.astype(int)))
    return p, wrong, edges


@pytest.mark.parametrize("nu_deg", [0.0, 60.0, 160.0, 200.0])
def test_violating_ranges_match_dense_sampling(nu_deg):
    path, nu = example_path(), RAD(nu_deg)
    result = solve_path(path, nu, 10.0)
    assert result.status is Status.INFEASIBLE
    assert "admissible ν on this path: (88.062°, 144.57°)" in result.message
    view = path.seen_from()
    sigma = math.copysign(1.0, radiation.projection(view.d_rho, view.d_phi, nu))
    bad = result.stats["violating_p"]
    p, wrong, edges = _dense_wrong_sign(path, nu, sigma)
    # every boundary strictly inside (0, 1) is a root of cos(ν + β), to rounding
    inner = [q for pair in bad for q in pair if 0.0 < q < 1.0]
    assert np.abs(np.cos(nu + path.beta(np.array(inner)))) == pytest.approx(0.0, abs=1e-12)
    # and the sampled sign changes are exactly those boundaries
    assert len(edges) == len(inner)
    assert np.array(inner) == pytest.approx(p[edges], abs=2.0 / p.size)
    for a, b in bad:
        inside = (p > a) & (p < b)
        assert wrong[inside].all()
    outside = np.ones(p.size, bool)
    for a, b in bad:
        outside &= ~((p >= a) & (p <= b))
    assert not wrong[outside].any()


def test_speed_law_refuses_a_violating_nu():
    with pytest.raises(FlightoptError, match="Remark 1"):
        speed_law(example_path(), RAD(60.0), 10.0)


def test_two_violating_ranges_at_nu_zero():
    """β falls from 125.43° through 90° to 1.938° and climbs back to 91.6° at the end: for
    ν = 0, σ = sign Δρ = +1 and cos β < 0 at both ends."""
    result = solve_path(example_path(), 0.0, 10.0)
    (a, b), (c, d) = result.stats["violating_p"]
    assert a == 0.0 and d == 1.0 and b < c


def test_touching_zero_at_the_interval_end_is_a_violation():
    """At ν = 90° − β_min the minimum of β touches the zero of cos(ν + β) (V = ∞ there)."""
    path = example_path()
    beta_min = path.seen_from().beta_range()[0]
    result = solve_path(path, math.pi / 2 - beta_min, 10.0)
    assert result.status is Status.INFEASIBLE
    ((a, b),) = result.stats["violating_p"]
    assert a == b == pytest.approx(math.pi / 5, abs=1e-9)
    assert solve_path(path, math.pi / 2 - beta_min + 1e-6, 10.0).status is Status.UNVERIFIED


def test_corollary_1_no_nu_when_beta_spans_more_than_180_deg():
    # a circle arc in (ρ, φ): β runs linearly from 0 to 200°
    path = _arc(0.0, 200.0)
    assert path_admissible_nu_deg(path) == []
    for nu_deg in (0.0, 45.0, 100.0, 300.0):
        result = solve_path(path, RAD(nu_deg), 1.0)
        assert result.status is Status.INFEASIBLE
        assert "Corollary 1" in result.message


def _arc(beta_0_deg, span_deg):
    """A circle arc in (ρ, φ) whose tangent angle runs linearly over [β0, β0 + span]."""
    t0, t = f"{RAD(beta_0_deg)!r}", f"({RAD(beta_0_deg)!r} + {RAD(span_deg)!r}*p)"
    return PolarFormulaPath(f"50*exp(0.5*(sin({t}) - sin({t0})))", f"-0.5*(cos({t}) - cos({t0}))")


def test_intervals_of_a_path_whose_beta_crosses_180_deg():
    path = _arc(150.0, 100.0)  # β ∈ [150°, 250°]: β_kr = 90°, (−60°, 20°) + k·180°
    expected = np.array([[120.0, 200.0], [300.0, 380.0]])
    assert np.array(path_admissible_nu_deg(path)) == pytest.approx(expected, abs=1e-9)


@settings(max_examples=15, deadline=None)
@given(st.floats(-math.pi, math.pi), st.floats(0.0, 2 * math.pi), st.booleans())
def test_admissible_nu_iff_remark_1_holds(nu, turn, arc):
    """The intervals and the root finding agree (β, relative to the line from the sensor,
    does not change when the path is turned about the sensor)."""
    if arc:
        path = _arc(150.0 + math.degrees(turn), 100.0)
    else:
        r, phi = example_formulas()
        path = PolarFormulaPath(r, f"{turn!r} + {phi}")
    inside = any(
        lo < math.degrees(nu) % 360.0 + k * 360.0 < hi
        for lo, hi in path_admissible_nu_deg(path)
        for k in (0, 1)
    )
    status = solve_path(path, nu, 10.0).status
    assert (status is Status.UNVERIFIED) == inside


# -- re-simulation -----------------------------------------------------------------------


@st.composite
def smooth_paths(draw):
    """ρ = ln r0 + a p + c sin(k π p + θ), φ = b p + d sin(m π p): smooth, off the sensor."""
    r0 = draw(st.floats(1.0, 1000.0))
    a = draw(st.floats(0.3, 1.5)) * draw(st.sampled_from([-1.0, 1.0]))
    b, d = draw(st.floats(-4.0, 4.0)), draw(st.floats(-0.3, 0.3))
    k, m = draw(st.integers(1, 3)), draw(st.integers(1, 3))
    c = draw(st.floats(-0.8, 0.8)) * abs(a) / (k * math.pi)  # |ρ'| ≥ 0.2|a|: no cusp
    theta = draw(st.floats(0.0, 2 * math.pi))
    rho = f"{math.log(r0)!r} + {a!r}*p + {c!r}*sin({k}*pi*p + {theta!r})"
    phi = f"{b!r}*p + {d!r}*sin({m}*pi*p)"
    form = draw(st.sampled_from(["polar", "cartesian", "table"]))
    if form == "polar":
        return PolarFormulaPath(f"exp({rho})", phi)
    path = FormulaPath(f"exp({rho})*cos({phi})", f"exp({rho})*sin({phi})")
    if form == "table":
        x, y = path.position(np.linspace(0.0, 1.0, 120))
        path = TablePath(tuple(x), tuple(y))
    return path


@settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(smooth_paths(), st.floats(0.1, 0.9), st.floats(0.5, 100.0))
def test_verification_passes_on_drawn_paths(path, where, duration):
    intervals = path_admissible_nu_deg(path)
    if not intervals:
        return
    lo, hi = intervals[0]
    nu = RAD(lo + where * (hi - lo))
    result, check = _solve_and_verify(path, nu, duration)
    assert check.passed, check.message
    assert result["risk"] == pytest.approx(result["spiral_risk"], rel=1e-14)
    assert check.errors["arrival_time"] <= 1e-9 * duration
    law = speed_law(path, nu, duration)
    p = np.linspace(0.0, 1.0, 9)
    assert law.parameter(law.time(p)) == pytest.approx(p, abs=1e-12)


def test_verification_fails_with_a_tampered_speed():
    case = CASES[0].problem
    result = solve_path(case.path, case.nu, case.duration)
    law = result.control_laws["speed"]
    for factor in (1 + 1e-6, 1 - 1e-6):
        tampered = dataclasses.replace(
            result, control_laws={"speed": lambda t, f=factor: f * law(t)}
        )
        check = verify_path(case.path, case.nu, case.duration, case.sensor, tampered)
        assert not check.passed
        assert check.errors["arrival_time"] > 50 * check.tolerances["arrival_time"]
    wrong_risk = dataclasses.replace(
        result, quantities={**result.quantities, "risk": 0.99 * result["risk"]}
    )
    check = verify_path(case.path, case.nu, case.duration, case.sensor, wrong_risk)
    assert not check.passed and check.errors["risk"] > check.tolerances["risk"]


def test_close_passes_by_the_sensor():
    """A straight pass 1e-5 of the path's size from the sensor: the grid refines there
    and the re-simulation confirms; at 1e-7 p no longer resolves the pass (ulp(p)/r ≈
    1e-9) and the verification fails rather than pass a risk it cannot confirm."""
    for eps, confirmed in ((1e-5, True), (1e-7, False)):
        path = FormulaPath("p - 0.5", f"{eps} + 0*p")
        (lo, hi), _ = path_admissible_nu_deg(path)
        nu = RAD(0.5 * (lo + hi))
        result, check = _solve_and_verify(path, nu, 1.0)
        assert result.stats["grid_nodes"] > 1025
        assert check.passed is confirmed, check.message


def test_sensor_elsewhere_is_the_same_problem_shifted():
    r, phi = "50*exp(0.3*p)", "1.5*p"
    here = PolarFormulaPath(r, phi)
    there = FormulaPath(f"7 + ({r})*cos({phi})", f"-3 + ({r})*sin({phi})")
    one, two = solve_path(here, RAD(40), 2.0), solve_path(there, RAD(40), 2.0, (7.0, -3.0))
    for name in ("risk", "C", "target_angle", "beta_max_deg"):
        assert one[name] == pytest.approx(two[name], rel=1e-12)


# -- formula vs table ----------------------------------------------------------------------


def test_formula_and_table_paths_agree():
    formula = example_path("cartesian")
    table = example_path("table", points=400)
    one, two = solve_path(formula, RAD(125), 10.0), solve_path(table, RAD(125), 10.0)
    assert two["target_angle"] == pytest.approx(one["target_angle"], abs=1e-12)
    assert two["risk"] == pytest.approx(one["risk"], rel=1e-12)  # the ends are table points
    assert two["beta_min_deg"] == pytest.approx(one["beta_min_deg"], abs=1e-5)
    assert two["beta_max_deg"] == pytest.approx(one["beta_max_deg"], abs=1e-5)
    # the same place and speed at the same time
    for name in ("x", "y", "speed"):
        assert two.trajectory[name] == pytest.approx(one.trajectory[name], rel=1e-5, abs=1e-4)
    assert verify_path(table, RAD(125), 10.0, (0.0, 0.0), two).passed


def test_paths_pickle_and_compare_by_definition():
    for path in (example_path("polar"), example_path("cartesian"), example_path("table", 20)):
        again = pickle.loads(pickle.dumps(path))
        assert again == path
        assert np.array(again.position(0.3)) == pytest.approx(np.array(path.position(0.3)))


# -- CSV -----------------------------------------------------------------------------------


def _write(tmp_path, text, name="path.csv"):
    file = tmp_path / name
    file.write_text(text, encoding="utf-8")
    return file


def test_csv_round_trip(tmp_path):
    x, y = example_path("cartesian").position(np.linspace(0.0, 1.0, 50))
    lines = ["# the example path of seed 003 §4", "t, X ,Y"]
    lines += [f"{k},{float(a)!r},{float(b)!r}" for k, (a, b) in enumerate(zip(x, y, strict=True))]
    path = read_path_csv(_write(tmp_path, "\n".join(lines) + "\n\n"))
    assert path == TablePath(tuple(x), tuple(y))


@pytest.mark.parametrize(
    "text, rule",
    [
        ("", "is empty"),
        ("a,b\n1,2\n", "has no column 'x'"),
        ("x,z\n1,2\n", "has no column 'y'"),
        ("x,y\n1,2\n3,oops\n4,5\n6,7\n", "line 3: y is not a number"),
        ("x,y\n1,2\n3,nan\n4,5\n6,7\n", "line 3: y is not a finite number"),
        ("x,y\n1,2\n3\n4,5\n6,7\n", "line 3: y is not a number"),
        ("x,y\n1,2\n3,4\n5,6\n", "has 3 point(s); a smooth path needs at least 4"),
    ],
)
def test_csv_errors_name_the_file(tmp_path, text, rule):
    with pytest.raises(InvalidInputError) as err:
        read_path_csv(_write(tmp_path, text))
    assert err.value.key == "path.file"
    assert rule in err.value.rule


def test_csv_missing_and_binary_files(tmp_path):
    with pytest.raises(InvalidInputError, match="no such file"):
        read_path_csv(tmp_path / "absent.csv")
    binary = tmp_path / "b.csv"
    binary.write_bytes(b"\xff\xfe\x00x,y")
    with pytest.raises(InvalidInputError, match="UTF-8"):
        read_path_csv(binary)


# -- bad inputs, named ---------------------------------------------------------------------


@pytest.mark.parametrize(
    "make, key, rule",
    [
        (lambda: FormulaPath("x", "0"), "path.x", "unknown name 'x'"),
        (lambda: FormulaPath("p", "__import__('os')"), "path.y", "unknown function"),
        (lambda: FormulaPath("p", "p.real"), "path.y", "attribute access"),
        (lambda: FormulaPath("sqrt(p - 0.5)", "1"), "path.x", "not finite at p = 0"),
        (lambda: FormulaPath("1 + (p-0.5)**2", "(p-0.5)**3"), "path", "tangent"),
        (lambda: FormulaPath("1 + 0*p", "2"), "path", "tangent is zero everywhere"),
        (lambda: PolarFormulaPath("p - 0.5", "p"), "path.r", "must be > 0"),
        (lambda: PolarFormulaPath("1", "log(p - 2)"), "path.phi", "not finite"),
        (lambda: TablePath((0, 1, 2), (1, 1, 1)), "path", "at least 4 points"),
        (lambda: TablePath((0, 1, 2, 3), (1, 1, 1)), "path.y", "as many values"),
        (lambda: TablePath((0, 1, math.nan, 3), (1, 1, 1, 1)), "path.x", "value 2"),
        (lambda: TablePath((0, 1, 1, 3), (1, 1, 1, 1)), "path", "points 1 and 2 coincide"),
        (lambda: TablePath.from_points([[0, 1, 2]]), "path", "(n, 2) array"),
    ],
)
def test_bad_paths_are_named(make, key, rule):
    with pytest.raises(InvalidInputError) as err:
        make()
    assert err.value.key == key
    assert rule in err.value.rule


@pytest.mark.parametrize(
    "path, sensor, rule",
    [
        (FormulaPath("p", "2*p"), (0.0, 0.0), "starts at the sensor"),
        (FormulaPath("1 - p", "0.5*(1 - p)"), (0.0, 0.0), "ends at the sensor"),
        (FormulaPath("p - 0.5", "2*p - 1"), (0.0, 0.0), "passes through the sensor"),
        (FormulaPath("3 + p - 0.37", "4 + p*p - 0.37**2"), (3.0, 4.0), "passes through"),
    ],
)
def test_paths_through_the_sensor_are_refused(path, sensor, rule):
    with pytest.raises(InvalidInputError) as err:
        path.seen_from(sensor)
    assert err.value.key == "path"
    assert rule in err.value.rule


def test_bad_solver_inputs_are_named():
    path = example_path()
    with pytest.raises(InvalidInputError, match="nu"):
        solve_path(path, math.nan, 1.0)
    with pytest.raises(InvalidInputError, match="duration"):
        solve_path(path, 1.0, 0.0)
    with pytest.raises(InvalidInputError, match="sensor"):
        solve_path(path, 1.0, 1.0, sensor=("a", 0))
