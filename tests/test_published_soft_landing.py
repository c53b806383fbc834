"""The seeds' soft-landing tables (MODELS.md §2), each value to its printed digits.

Test names follow the source: moravec2011 = seed 001 (Moravec, BUT Brno 2011),
resl2016 = seed 002 (Resl, BUT Brno 2016); tabN_M is the table the values are printed
under. Both methods must reproduce them: the closed forms and the shooting.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.optimize import fsolve

import flightopt
from flightopt.problems.landing_cases import CASES
from flightopt.verification.landing import simulate

BY_ID = {case.id: case for case in CASES}


def _expected(ref):
    return ref.printed if ref.corrected is None else ref.corrected


@pytest.mark.parametrize("method", ["closed-form", "shooting"])
@pytest.mark.parametrize("case_id", list(BY_ID))
def test_published_times_reproduced(case_id, method):
    case = BY_ID[case_id]
    result = flightopt.solve(case.problem, method=method)
    assert result.success, result.message
    assert result.verification.passed
    for ref in case.references:
        value = result[ref.quantity]
        # agreement to the printed digits: within half a unit of the last printed place
        assert abs(value - _expected(ref)) <= ref.half_unit, (ref.quantity, value)


def test_moravec2011_tab4_2_printed_pair_is_an_erratum():
    """Seed 001 §4.2 prints t* = 15.4758 s, T = 84.7991 s for the constant-mass case.

    Evidence that these are wrong: (1) flown, they come to rest 1.44 km below ground;
    (2) they are exactly what the seed's equations give with its misprinted constant
    c10 = αk/m0·(t*)² + y0 instead of αk/(2m0)·(t*)² + y0; (3) the correct pair
    (13.6395 s, 74.7367 s) passes the re-simulation.
    """
    case = BY_ID["moravec2011_tab4_2"]
    p = case.problem
    _, end = simulate(p, 15.4758, 84.7991)
    assert end[0] == pytest.approx(-1437.0, abs=0.5)  # y(T): 1.44 km below the surface
    assert abs(end[1]) < 1e-2  # v(T) ≈ 0: it does stop, underground

    m0, k, a, g, y0 = 1.0, 1200.0, 0.01, 9.81, 5000.0
    ak = a * k / m0

    def seed_equations(x, c10_factor):
        ts, T = x
        v = ak * T - g * T - ak * ts  # seed 001 eq. (4.16), v0 = 0
        y = ak / 2 * T**2 - g * T**2 / 2 - ak * T * ts + c10_factor * ak * ts**2 + y0  # (4.17)
        return [v, y]

    as_printed = fsolve(seed_equations, [15.0, 80.0], args=(1.0,), xtol=1e-13)
    corrected = fsolve(seed_equations, [15.0, 80.0], args=(0.5,), xtol=1e-13)
    np.testing.assert_allclose(as_printed, [15.4758, 84.7991], atol=0.5e-4)
    np.testing.assert_allclose(corrected, [13.6395, 74.7367], atol=0.5e-4)

    result = flightopt.solve(p)
    assert result.success and result.verification.passed
    assert result["switch_time"] == pytest.approx(corrected[0], abs=1e-9)
    assert result["final_time"] == pytest.approx(corrected[1], abs=1e-9)


def test_printed_values_of_correct_cases_land_within_their_rounding():
    """The printed 4-decimal times of the correct cases land the rocket to within what
    a 0.5e-4 s rounding of t* can move it (|ẏ(t*)|·0.5e-4 s plus the same for T)."""
    for case in CASES:
        if case.references[0].corrected is not None:
            continue
        ts, T = (ref.printed for ref in case.references)
        _, end = simulate(case.problem, ts, T)
        exact = flightopt.solve(case.problem)
        _, at_switch = simulate(case.problem, exact["switch_time"], exact["switch_time"])
        bound = 2 * abs(at_switch[1]) * 0.5e-4
        assert abs(end[0]) < bound, (case.id, end)


def test_reproduce_rows_cover_every_published_value():
    from flightopt.reproduce import rows

    table = [r for r in rows() if r.case in BY_ID]
    assert len(table) == sum(len(c.references) for c in CASES) == 12
    verdicts = {(r.case, r.quantity): r.verdict for r in table}
    assert verdicts.pop(("moravec2011_tab4_2", "switch_time")) == "erratum"
    assert verdicts.pop(("moravec2011_tab4_2", "final_time")) == "erratum"
    assert set(verdicts.values()) == {"match"}
    erratum = next(r for r in table if r.verdict == "erratum")
    assert "y(T) = -1437.0 m" in erratum.evidence
    assert erratum.corrected == 13.6395


def test_moravec2011_eq_4_11_drops_a_factor_k_harmlessly_for_m0_1():
    """MODELS.md §2: seed 001 eq. (4.11) prints exp{(−γT + v0 + ln m0)/k}; from v(T) = 0 it
    must be exp{(−γT + v0 + k ln m0)/k}. With the seed's m0 = 1 (ln m0 = 0) the typo is
    invisible; with seed 002's m0 = 1000 only the corrected form gives t*."""

    def t_switch_from_T(T, m0, k, alpha, g, v0, k_factor):
        return (np.exp((-g * T + v0 + k_factor * np.log(m0)) / k) + alpha * T - m0) / alpha

    for case_id, m0, k, alpha in (
        ("moravec2011_tab4_1", 1.0, 1200.0, 0.01),
        ("resl2016_tab4_2", 1000.0, 1000.0, 50.0),
    ):
        exact = flightopt.solve(BY_ID[case_id].problem)
        T = exact["final_time"]
        corrected = t_switch_from_T(T, m0, k, alpha, 9.81, 0.0, k_factor=k)
        printed = t_switch_from_T(T, m0, k, alpha, 9.81, 0.0, k_factor=1.0)
        assert corrected == pytest.approx(exact["switch_time"], abs=1e-9)
        if m0 == 1.0:
            assert printed == corrected
        else:
            assert abs(printed - exact["switch_time"]) > 1.0  # seconds off
