"""No admissible solution: both methods say so, with the physical reason."""

from __future__ import annotations

import json

import pytest

import flightopt
from flightopt import Environment, InitialState, SoftLanding, Status, Vehicle
from flightopt.cli import main


def _landing(k=1200.0, dry=0.0, constant=False, H=5000.0, V=0.0, drag=0.0):
    return SoftLanding(
        vehicle=Vehicle(
            mass=1.0, exhaust_velocity=k, max_mass_flow=0.01, dry_mass=dry, constant_mass=constant
        ),
        initial=InitialState(altitude=H, velocity=V),
        environment=Environment(drag_coefficient=drag),
    )


RESL_CONSTANT_LOW_FAST = SoftLanding(
    vehicle=Vehicle(mass=1000.0, exhaust_velocity=1000.0, max_mass_flow=50.0, constant_mass=True),
    initial=InitialState(altitude=100.0, velocity=-200.0),
)

CASES = {
    # seed 001 with k halved, constant mass: αk/(m0 g) = 6/9.81
    "low_thrust": (
        _landing(k=600.0, constant=True),
        "thrust-to-weight ratio 0.612 < 1: a constant-mass rocket cannot stop",
    ),
    # seed 001 Tab. 4.1 burns 0.3451 kg; with a 0.8 kg dry mass only 0.2 kg is there
    "propellant": (_landing(dry=0.8), "needs 0.3451 kg of propellant, has 0.2 kg"),
    # 200 m/s down at 100 m: an immediate burn (B = 40.19 m/s²) meets the ground at
    # sqrt(200² − 2·40.19·100) = 178.8 m/s
    "below_curve": (
        RESL_CONSTANT_LOW_FAST,
        "already below the stopping curve at t = 0: start the burn immediately "
        "and it still reaches the ground at 179 m/s",
    ),
    "at_rest": (_landing(H=0.0), "already at rest on the ground"),
}


@pytest.mark.parametrize("method", ["closed-form", "shooting"])
@pytest.mark.parametrize("name", list(CASES))
def test_infeasible_reason(name, method):
    problem, expected = CASES[name]
    result = flightopt.solve(problem, method=method)
    assert result.status is Status.INFEASIBLE
    assert not result.success
    assert result.message.startswith(expected), result.message


@pytest.mark.parametrize("method", ["closed-form", "shooting"])
def test_below_curve_with_drag_and_variable_mass(method):
    """The impact speed in the message is the one an immediate burn really reaches."""
    for problem in (
        _landing(H=50.0, V=-150.0, constant=True, drag=1e-4),
        _landing(H=50.0, V=-150.0),
    ):
        result = flightopt.solve(problem, method=method)
        assert result.status is Status.INFEASIBLE
        assert "below the stopping curve" in result.message
        from flightopt.solvers.shooting.landing_flight import immediate_burn_impact_speed

        assert f"{immediate_burn_impact_speed(problem):.3g} m/s" in result.message


def test_infeasible_cli_prints_json_and_exits_3(tmp_path, capsys):
    path = tmp_path / "weak.toml"
    path.write_text(
        'problem = "soft-landing"\n[vehicle]\nmass = 1.0\nexhaust_velocity = 600.0\n'
        "max_mass_flow = 0.01\nconstant_mass = true\n[initial]\naltitude = 5000.0\n"
    )
    assert main(["solve", str(path), "--json"]) == 3
    out = json.loads(capsys.readouterr().out)
    assert out["status"] == "infeasible"
    assert out["switch_time"] is None
    assert out["message"].startswith(CASES["low_thrust"][1])


def test_closed_form_refuses_a_problem_it_cannot_solve():
    problem = _landing(drag=1e-4)  # variable mass with drag: no closed form
    with pytest.raises(flightopt.UnknownMethodError, match="variable mass with drag"):
        flightopt.solve(problem, method="closed-form")
    assert flightopt.solve(problem).method == "shooting"
