"""The batch re-simulation of soft landings (sweeps) against the single one."""

from __future__ import annotations

import numpy as np
import pytest

from flightopt import solve
from flightopt.problems.landing import Environment, InitialState, SoftLanding, Vehicle
from flightopt.solvers.closed_form.landing import solve_batch
from flightopt.verification.landing_batch import verify_batch

VEHICLE = {"mass": 1000.0, "exhaust_velocity": 1000.0, "max_mass_flow": 50.0}
CASES = [  # (constant_mass, drag coefficient)
    (False, 0.0),
    (True, 0.0),
    (True, 0.3),
]


def _grid():
    H, V = np.meshgrid(np.linspace(500, 20000, 12), [-150.0, -40.0, 0.0, 15.0])
    return H.ravel(), V.ravel()


@pytest.mark.parametrize("constant_mass, drag", CASES)
def test_batch_verdicts_and_misses_match_single_verification(constant_mass, drag):
    H, V = _grid()
    kw = dict(altitude=H, velocity=V, **VEHICLE, drag_coefficient=drag, constant_mass=constant_mass)
    out = solve_batch(**kw)
    check = verify_batch(
        **kw,
        switch_time=out["switch_time"],
        final_time=out["final_time"],
        final_mass=out["final_mass"],
    )
    for i in range(H.size):
        problem = SoftLanding(
            vehicle=Vehicle(**VEHICLE, constant_mass=constant_mass),
            initial=InitialState(altitude=H[i], velocity=V[i]),
            environment=Environment(drag_coefficient=drag),
        )
        single = solve(problem, method="closed-form")
        if not check["resolved"][i]:
            assert drag > 0 and V[i] > 0  # the apex case, left to solve_ivp
            continue
        assert check["passed"][i] == single.success
        for name in ("altitude_error", "velocity_error"):
            # solve_ivp's miss is the exact flight's to ~1e-11 of the tolerance; the batch
            # miss must be within its own error estimate of it.
            limit = check[f"tolerance.{name}"][i]
            gap = abs(check[name][i] - single.verification.errors[name])
            assert gap <= check[f"estimate.{name}"][i] + 1e-3 * limit


def test_a_wrong_switch_time_fails():
    H, V = _grid()
    kw = dict(altitude=H, velocity=V, **VEHICLE)
    out = solve_batch(**kw)
    late = out["switch_time"] * (1 + 1e-6)
    check = verify_batch(
        **kw, switch_time=late, final_time=out["final_time"], final_mass=out["final_mass"]
    )
    assert check["resolved"].all() and not check["passed"].any()
    assert (check["altitude_error"] > check["tolerance.altitude_error"]).all() | (
        check["velocity_error"] > check["tolerance.velocity_error"]
    ).all()


def test_too_little_propellant_fails_on_the_excess():
    H, V = _grid()
    out = solve_batch(altitude=H, velocity=V, **VEHICLE)
    dry = 1000.0 - out["propellant_used"] * 0.99
    check = verify_batch(
        altitude=H,
        velocity=V,
        **VEHICLE,
        dry_mass=dry,
        switch_time=out["switch_time"],
        final_time=out["final_time"],
        final_mass=out["final_mass"],
    )
    assert not check["passed"].any()
    assert (check["propellant_excess"] > 0).all()


def test_inadmissible_times_are_unresolved():
    check = verify_batch(
        altitude=[1000.0, 1000.0],
        velocity=0.0,
        **VEHICLE,
        switch_time=[np.nan, 5.0],
        final_time=[10.0, 4.0],
        final_mass=900.0,
    )
    assert not check["resolved"].any() and not check["passed"].any()
