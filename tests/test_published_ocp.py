"""Published optimal-control values, reproduced (OptimalControl.jl-style test problems).

Each case of `flightopt.problems.ocp_cases` carries its reference values and the method
that reproduces them; the closed forms and the collocation must both match the landers.
"""

from __future__ import annotations

import math

import pytest

import flightopt
from flightopt.problems.landing_cases import CASES as SEED_CASES
from flightopt.problems.ocp_cases import CASES, MEDITCH, MOON_LANDER


@pytest.fixture(scope="module")
def results():
    return {c.id: flightopt.solve(c.problem, c.method, **dict(c.options)) for c in CASES}


@pytest.mark.parametrize("case", CASES, ids=[c.id for c in CASES])
def test_reproduces_printed_digits(case, results):
    result = results[case.id]
    assert result.success, result.message
    for ref in case.references:
        assert ref.agrees(result[ref.quantity]), (ref.quantity, result[ref.quantity], ref.printed)


def test_meditch_objective_is_two_sqrt_17(results):
    r = results["meditch_lander_collocation"]
    assert r["propellant_used"] == pytest.approx(2 * math.sqrt(17), abs=1e-12)
    assert "structure u: lower → upper" in r.message


def test_cops_mesh_value_is_the_unrefined_trapezoidal_nlp(results):
    r = results["cops_goddard_trapezoidal_100"]
    assert r.method == "trapezoidal" and r.solution.phases[0].scheme.intervals == 100
    assert r.stats["iterations"] <= 25  # the target for COPS Goddard n = 100
    assert round(r["final_altitude"], 7) == 1.0128320


def test_goddard_is_bang_singular_bang(results):
    """The continuous Goddard optimum: full thrust, a singular arc, then coasting."""
    r = results["cops_goddard_continuous"]
    assert "structure T: upper → interior → lower" in r.message
    assert len(r.solution.phases) == 3
    # Measured (Hermite–Simpson 200 and 300 intervals, Radau 150 and 200): h(T) from
    # 1.0128369171 to 1.0128369181, the singular arc from 0.0235088–0.0235098 to
    # 0.0727119–0.0727224. The end of the singular arc is the least determined number
    # (h(T) is flat in it to second order).
    assert r["singular_arc_start"] == pytest.approx(0.023509, abs=2e-6)
    assert r["singular_arc_end"] == pytest.approx(0.072717, abs=2e-5)
    assert r["final_altitude"] == pytest.approx(1.0128369176, abs=1e-9)
    # σ < 0 on the full-thrust arc (the coast rides m = m_f and is not counted).
    assert r.stats["switching_function_agreement"] == 1.0
    full, singular, coast = (ph.U[:, 0] for ph in r.solution.phases)
    assert full.min() == 3.5 and coast.max() == 0.0
    assert 0 < singular.min() and singular.max() < 3.5


@pytest.mark.parametrize("case", SEED_CASES, ids=[c.id for c in SEED_CASES])
@pytest.mark.parametrize("method", ["hermite-simpson", "radau"])
def test_collocation_finds_the_seeds_structure_and_times(case, method):
    """No structure assumed: the collocation must find free fall then full thrust and
    the closed forms' t* and T (to 1e-6 s after refinement)."""
    exact = flightopt.solve(case.problem, "shooting")
    r = flightopt.solve(case.problem, method)
    assert r.success, r.message
    assert "structure u: lower → upper" in r.message
    assert r["switch_time"] == pytest.approx(exact["switch_time"], abs=1e-6)
    assert r["final_time"] == pytest.approx(exact["final_time"], abs=1e-6)
    # The minimum principle agrees: σ = ∂H/∂u > 0 while coasting, < 0 while burning
    # (measured: 1.0, except 0.997 for Resl Tab. 4.2, one sample next to the switch).
    assert r.stats["switching_function_agreement"] >= 0.99


@pytest.mark.parametrize("problem", [MEDITCH, MOON_LANDER], ids=["meditch", "moon"])
def test_closed_form_and_collocation_agree(problem):
    exact = flightopt.solve(problem)
    r = flightopt.solve(problem, "radau", intervals=100)
    for q in ("switch_time", "final_time", "propellant_used"):
        assert r[q] == pytest.approx(exact[q], abs=1e-9)


def test_goddard_scenario_errors_name_the_rocket_key(tmp_path):
    from flightopt.errors import InvalidInputError
    from flightopt.io.scenario import loads

    with pytest.raises(InvalidInputError) as info:
        loads('problem = "goddard"\n[rocket]\nmax_thrust = 0.5\n')
    assert str(info.value).startswith("rocket.max_thrust: must exceed the initial weight")
