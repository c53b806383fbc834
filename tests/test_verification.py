"""The verification is a real check: wrong answers fail it, and a failure is never a
success."""

from __future__ import annotations

from dataclasses import replace

import pytest

import flightopt
from flightopt import Status
from flightopt.problems.landing_cases import CASES
from flightopt.result import Result
from flightopt.verification import verify

CASE = CASES[0]  # seed 001 Tab. 4.1


def _claim(t_switch, t_final):
    return Result(
        "soft-landing",
        "test",
        Status.UNVERIFIED,
        "hand-made answer",
        {"switch_time": t_switch, "final_time": t_final},
    )


def test_exact_answer_passes():
    result = flightopt.solve(CASE.problem)
    check = verify(CASE.problem, result)
    assert check.passed
    assert check.errors["altitude_error"] < 1e-8  # m; tolerance is 5e-5 m here


@pytest.mark.parametrize("dt", [1e-3, -1e-3, 1e-5])
def test_perturbed_switch_time_fails(dt):
    exact = flightopt.solve(CASE.problem)
    claim = _claim(exact["switch_time"] + dt, exact["final_time"])
    checked = claim.with_verification(verify(CASE.problem, claim))
    assert checked.status is Status.VERIFICATION_FAILED
    assert not checked.success
    assert "misses the soft landing" in checked.message


def test_printed_rounded_times_are_not_exact_solutions():
    """Four printed decimals land within centimetres, not to the verification's 1e-8."""
    checked = verify(CASE.problem, _claim(17.2635, 51.7701))
    assert not checked.passed
    assert checked.errors["altitude_error"] < 0.05


def test_inadmissible_times_fail():
    assert not verify(CASE.problem, _claim(10.0, 5.0)).passed


def test_propellant_beyond_dry_mass_fails():
    problem = replace(CASE.problem, vehicle=replace(CASE.problem.vehicle, dry_mass=0.7))
    exact = flightopt.solve(CASE.problem)  # burns 0.345 kg; only 0.3 kg available now
    checked = verify(problem, exact)
    assert not checked.passed
    assert checked.errors["propellant_excess"] == pytest.approx(0.045066, abs=1e-6)


def test_garbage_solver_is_caught(monkeypatch):
    """If a solver returned garbage, solve() would report verification-failed."""
    from flightopt import solvers

    method = solvers.choose(CASE.problem, "closed-form")
    fake = replace(method, solve=lambda p: _claim(20.0, 50.0))
    monkeypatch.setattr(solvers, "choose", lambda problem, name: fake)
    result = flightopt.solve(CASE.problem)
    assert result.status is Status.VERIFICATION_FAILED
    assert result.status.exit_code == 4


def test_trajectory_is_the_re_simulated_flight():
    result = flightopt.solve(CASE.problem)
    traj = result.trajectory
    assert traj.t[0] == 0 and traj.t[-1] == pytest.approx(result["final_time"])
    assert traj["altitude"][0] == 5000.0
    assert abs(traj["altitude"][-1]) < 1e-6 and abs(traj["velocity"][-1]) < 1e-6
    assert traj["mass"][-1] == pytest.approx(result["final_mass"], rel=1e-10)
    assert traj.events["switch"] == result["switch_time"]
    burning = traj.t > result["switch_time"]
    assert (traj["thrust"][burning] == 0.01 * 1200).all()
    assert (traj["thrust"][traj.t < result["switch_time"]] == 0).all()


def test_a_success_cannot_be_built_without_a_passed_verification():
    with pytest.raises(ValueError, match="passed verification"):
        Result("soft-landing", "test", Status.SUCCESS, "claimed", {"switch_time": 1.0})
