"""Claims the seeds make in words, checked by computation (MODELS.md §2)."""

from __future__ import annotations

import pytest

import flightopt
from flightopt.problems.landing_cases import CASES

BY_ID = {c.id: c for c in CASES}


def _halve_k(problem):
    from dataclasses import replace

    vehicle = replace(problem.vehicle, exhaust_velocity=problem.vehicle.exhaust_velocity / 2)
    return replace(problem, vehicle=vehicle)


@pytest.mark.parametrize("method", ["closed-form", "shooting"])
def test_moravec2011_halving_k_makes_constant_mass_unsolvable(method):
    """Seed 001 §4.2: 'if we halved k, the system (4.16), (4.17) has no admissible
    solution'. True: the thrust-to-weight ratio becomes 0.612."""
    result = flightopt.solve(_halve_k(BY_ID["moravec2011_tab4_2"].problem), method=method)
    assert result.status is flightopt.Status.INFEASIBLE
    assert "thrust-to-weight ratio 0.612 < 1" in result.message


@pytest.mark.parametrize("method", ["closed-form", "shooting"])
def test_moravec2011_halving_k_keeps_variable_mass_solvable(method):
    """Seed 001 §4.2: '... with variable mass, halving k does not affect solvability'.
    True: the rocket starts with thrust below its weight, but burning mass raises the
    ratio above 1 in time; it lights at t* = 1.8371 s and lands at T = 69.9974 s,
    burning 0.68 of its 1 kg (no dry mass in the seed)."""
    result = flightopt.solve(_halve_k(BY_ID["moravec2011_tab4_1"].problem), method=method)
    assert result.success, result.message
    assert result["switch_time"] == pytest.approx(1.8371, abs=0.5e-4)
    assert result["final_time"] == pytest.approx(69.9974, abs=0.5e-4)
    assert result["final_mass"] == pytest.approx(0.3184, abs=0.5e-4)


def test_seeds_intuitions_hold():
    """Seed 001: constant mass must light earlier than variable mass; drag delays it.
    Seed 002: the same ordering for its parameters."""
    t = {cid: flightopt.solve(c.problem)["switch_time"] for cid, c in BY_ID.items()}
    assert t["moravec2011_tab4_2"] < t["moravec2011_tab4_1"]
    assert t["moravec2011_tab4_3"] > t["moravec2011_tab4_2"]
    assert t["resl2016_tab4_1"] < t["resl2016_tab4_2"]
    assert t["resl2016_tab4_3"] > t["resl2016_tab4_1"]
