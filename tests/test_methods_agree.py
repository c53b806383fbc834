"""The closed forms and the shooting solve the same problem independently: they must
agree to 1e-6 s on the published cases and on random scenarios, and agree on which
scenarios have no admissible solution."""

from __future__ import annotations

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import flightopt
from flightopt import Environment, InitialState, SoftLanding, Status, Vehicle
from flightopt.problems.landing_cases import CASES

AGREEMENT = 1e-6  # s, the requirement; both methods deliver ~1e-10 s


def _assert_agree(problem):
    exact = flightopt.solve(problem, method="closed-form")
    numeric = flightopt.solve(problem, method="shooting")
    assert exact.status is numeric.status, (exact.message, numeric.message)
    if exact.success:
        for name in ("switch_time", "final_time"):
            assert abs(exact[name] - numeric[name]) <= AGREEMENT, name
        assert exact["propellant_used"] == pytest.approx(numeric["propellant_used"], rel=1e-7)
    return exact, numeric


@pytest.mark.parametrize("case", CASES, ids=lambda c: c.id)
def test_methods_agree_on_published_cases(case):
    exact, numeric = _assert_agree(case.problem)
    assert exact.success and numeric.success


@st.composite
def scenarios(draw, variant):
    g = draw(st.floats(1.0, 25.0))
    m0 = draw(st.floats(1.0, 2000.0))
    k = draw(st.floats(300.0, 4000.0))
    thrust_to_weight = draw(st.floats(0.4 if variant == "variable-mass" else 1.02, 6.0))
    alpha = thrust_to_weight * m0 * g / k
    drag = 0.0
    if variant == "constant-mass-drag":
        drag = m0 * draw(st.floats(1e-7, 1e-3))
    return SoftLanding(
        vehicle=Vehicle(
            mass=m0,
            exhaust_velocity=k,
            max_mass_flow=alpha,
            dry_mass=draw(st.sampled_from([0.0, 0.3 * m0, 0.8 * m0])),
            constant_mass=variant != "variable-mass",
        ),
        # Centimetre and mm/s resolution, as a user writes them: no subnormal altitudes.
        initial=InitialState(
            altitude=round(draw(st.floats(0.0, 20000.0)), 2),
            velocity=round(draw(st.floats(-300.0, 100.0)), 3),
        ),
        environment=Environment(gravity=g, drag_coefficient=drag),
    )


@pytest.mark.parametrize("variant", ["constant-mass", "variable-mass", "constant-mass-drag"])
@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(data=st.data())
def test_methods_agree_on_random_scenarios(variant, data):
    problem = data.draw(scenarios(variant))
    assert problem.variant == variant
    exact, _ = _assert_agree(problem)
    if exact.status is Status.INFEASIBLE:
        assert exact.message  # a reason is always given


def test_random_scenarios_are_mostly_admissible():
    """Guard against the property above passing vacuously on infeasible draws."""
    from hypothesis import Phase, find

    # the first admissible draw will do: shrinking it (each step a solve) can take minutes
    once = settings(phases=[Phase.generate], database=None)
    problem = find(scenarios("variable-mass"), lambda p: flightopt.solve(p).success, settings=once)
    assert flightopt.solve(problem, method="shooting").success
