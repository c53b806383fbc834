"""The Zermelo fan does not miss: its answer does not depend on the fan's size, closest
approaches are followed by continuity, and the peer collection's problems (dabry,
`problems.zermelo_peer_cases`) are solved, checked against exact references where one
exists."""

from __future__ import annotations

import math

import pytest
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

import flightopt
from flightopt.models.wind import LinearShear, Uniform
from flightopt.problems.zermelo import Point, Zermelo
from flightopt.problems.zermelo_peer_cases import CASES
from flightopt.solvers.shooting import zermelo as shooting

SIZES = (36, 72, 144, 360)
PEER = {case.id: case.problem for case in CASES}


def _solve(problem, size, monkeypatch):
    monkeypatch.setattr(shooting, "FAN", size)
    result = flightopt.solve(problem, method="shooting")
    assert result.success, result.message
    return result


@pytest.mark.parametrize(
    "name, T",
    [
        # an extremal must be followed past many closest approaches (the vehicle rides a
        # moving bubble of still air; the answer is the symmetric path along the axis)
        ("trap", None),
        # a band of counter-current: the approaches' numbering jumps between headings
        ("stream", 5.267491044),
        # the fastest hit is very sensitive to the heading (slope ~3e4 m/rad): the
        # faster of two extremals, 1.0178077 against 1.0229962
        ("three_obstacles", 1.017807713),
    ],
)
@pytest.mark.parametrize("size", (36, 72))
def test_the_issues_hard_peer_cases_are_found(name, T, size, monkeypatch):
    """The three kinds of reachable target the fan used to report as infeasible
    (dabry's trap, stream and three_obstacles), found whatever the fan's size."""
    result = _solve(PEER[name], size, monkeypatch)
    expected = _trap_axis_time() if T is None else T
    assert result["final_time"] == pytest.approx(expected, abs=2e-9)


@pytest.mark.parametrize("size", SIZES)
def test_uniform_wind_time_for_every_fan_size(size, monkeypatch):
    """Straight line at constant ground speed s = ê·w + sqrt((ê·w)² − |w|² + V²)."""
    wind, start = Uniform(0.3, 0.1), (2.0, 1.0)
    result = _solve(Zermelo(1.0, wind, Point(*start), Point(0.0, 0.0)), size, monkeypatch)
    d = math.hypot(*start)
    ew = -(start[0] * 0.3 + start[1] * 0.1) / d
    assert result["final_time"] == pytest.approx(d / (ew + math.sqrt(ew**2 - 0.1 + 1)), rel=1e-10)


@pytest.mark.parametrize("size", SIZES)
def test_peer_linear_is_the_closed_form_for_every_fan_size(size, monkeypatch):
    """dabry's "linear" (u = y) is flightopt's linear shear with rate −1."""
    exact = flightopt.solve(
        Zermelo(1.0, LinearShear(-1.0), Point(0, 0), Point(1, 0)), method="closed-form"
    )
    result = _solve(PEER["linear"], size, monkeypatch)
    assert result["final_time"] == pytest.approx(exact["final_time"], abs=1e-9)


def test_peer_big_rankine_is_the_rotating_frame_time():
    """Inside a Rankine core the air turns as a solid at ω = Γ/(2πR²): in the frame turning
    with it the air is still, the path straight at the airspeed V, and the target runs
    round its circle. T is the first time the target there is V·T from the start."""
    omega, airspeed = 1 / (2 * math.pi), 0.01
    start, target = (-0.3, 0.0), 0.8  # about the vortex centre (0.5, 0.5)

    def gap(T):
        q = (target * math.cos(omega * T), target * math.sin(omega * T))
        return math.hypot(q[0] - start[0], q[1] - start[1]) - airspeed * T

    exact = brentq(gap, 50.0, 59.0, xtol=1e-13)
    result = flightopt.solve(PEER["big_rankine"], method="shooting")
    assert result.success, result.message
    assert result["final_time"] == pytest.approx(exact, abs=1e-8)


def _trap_axis_time() -> float:
    """The trap is symmetric about y = 0: the extremal setting out along +x stays on the
    axis, ẋ = 1 + u(x, 0, t). The time it reaches x = 1."""
    (u,) = [PEER["trap"].wind]

    def rhs(t, s):
        return [1.0 + float(u.velocity(float(s[0]), 0.0, float(t))[0])]

    def arrive(t, s):
        return s[0] - 1.0

    arrive.terminal = True
    sol = solve_ivp(rhs, (0, 10), [0.0], rtol=1e-12, atol=1e-12, events=arrive)
    return float(sol.t_events[0][0])


def test_peer_trap_rides_the_bubble_along_the_axis():
    result = flightopt.solve(PEER["trap"], method="shooting")
    assert result.success, result.message
    assert result["final_time"] == pytest.approx(_trap_axis_time(), abs=1e-8)


@pytest.mark.slow
@pytest.mark.parametrize("name", sorted(set(PEER) - {"moving_vortices"}))
def test_peer_case_is_solved_the_same_for_every_fan_size(name, monkeypatch):
    times = [_solve(PEER[name], size, monkeypatch)["final_time"] for size in SIZES]
    assert max(times) - min(times) <= 1e-8 * max(times[0], 1.0), times


@pytest.mark.slow
def test_peer_moving_vortices_for_two_fan_sizes(monkeypatch):
    """Four moving vortices with cores of 1 mm (32 m/s at the core's edge): the extremals
    drawn into them make each solve take about a minute, so two fan sizes only."""
    times = [_solve(PEER["moving_vortices"], size, monkeypatch)["final_time"] for size in (36, 72)]
    assert times[0] == pytest.approx(times[1], abs=1e-8)
    assert times[0] == pytest.approx(0.8341152362, abs=1e-9)


def test_a_wind_far_faster_than_the_airspeed():
    """Carried half round a vortex at 16 000 × the airspeed: the front is a speck that
    moves far between two records. The reference is the answer of the fan by numbered
    closest approaches (commit a385245), an independent method: 0.19736797029 s."""
    wind = flightopt.wind.RankineVortex(x0=0.0, y0=0.0, circulation=100.0, core_radius=0.5)
    problem = Zermelo(0.001, wind, Point(1.0, 0.0), Point(-1.0, 0.0))
    result = flightopt.solve(problem, method="shooting")
    assert result.success, result.message
    assert result["final_time"] == pytest.approx(0.19736797029, rel=1e-9)
