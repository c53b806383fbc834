"""Zermelo navigation on the sphere against exact answers.

- Still air: the great circle, T = R·σ/V (σ the central angle), on routes across the
  ±180° meridian and over a pole.
- Solid-body rotation u = U cos φ (Williamson et al. 1992, test case 1 with α = 0): the
  air turns with angular rate Ω = U/R, so in the turning frame it is still and the route
  is a great circle to where the target is *then*: T solves V·T = R·σ(start,
  (φ_T, λ_T − Ω T)), found here by an independent root finder.
- The steering law in Cartesian form (what the solver flies) equals the latitude–longitude
  form of `problems.zermelo_sphere` (the Hamiltonian's), at random states and winds.
"""

from __future__ import annotations

import json
import math
import subprocess
import sys
from dataclasses import replace

import numpy as np
import pytest
from scipy.optimize import brentq

import flightopt
from flightopt import LatLon, ZermeloSphere
from flightopt.errors import InvalidInputError
from flightopt.io.scenario import loads
from flightopt.problems.zermelo_sphere import central_angle
from flightopt.solvers.shooting.zermelo_sphere_flight import extremal_rhs
from flightopt.verification.zermelo_sphere import verify

STILL = flightopt.wind.SolidBodyRotation(0.0)
ROUTES = {
    "Prague-New York": ((50.08, 14.42), (40.71, -74.01)),
    "across 180°": ((10.0, 170.0), (-20.0, -160.0)),
    "over the pole": ((80.0, 0.0), (80.0, 180.0)),
    "along the equator": ((0.0, -30.0), (0.0, 45.0)),
}


@pytest.mark.parametrize("route", ROUTES)
def test_still_air_gives_the_great_circle_time(route):
    a, b = ROUTES[route]
    problem = ZermeloSphere(100.0, STILL, LatLon(*a), LatLon(*b))
    result = flightopt.solve(problem)
    assert result.success, result.message
    assert result.method == "shooting"
    assert result["final_time"] == pytest.approx(problem.great_circle_time, rel=1e-10)
    lat, lon = result.trajectory["lat"], result.trajectory["lon"]
    assert (lat[0], lon[0]) == pytest.approx(a, abs=1e-9)
    assert lat[-1] == pytest.approx(b[0], abs=1e-7)


def _turning_frame_time(problem: ZermeloSphere, U: float) -> float:
    """The first T with V·T = R·σ(start, target turned back by Ω T)."""
    omega = U / problem.radius

    def gap(T):
        moved = LatLon(
            problem.target.lat, math.degrees(math.radians(problem.target.lon) - omega * T)
        )
        return problem.airspeed * T - problem.radius * central_angle(problem.start, moved)

    T = np.linspace(0.0, 5 * problem.great_circle_time, 5001)
    g = np.array([gap(t) for t in T])
    i = int(np.argmax(g >= 0))  # g(0) < 0; the first sign change
    return brentq(gap, T[i - 1], T[i], xtol=1e-13, rtol=1e-15)


@pytest.mark.parametrize(
    "U, route",
    [
        (20.0, "Prague-New York"),
        (-20.0, "Prague-New York"),
        (40.0, "over the pole"),
        (50.0, "across 180°"),
        (90.0, "along the equator"),
    ],
)
def test_solid_body_rotation_seen_from_the_turning_frame(U, route):
    a, b = ROUTES[route]
    problem = ZermeloSphere(100.0, flightopt.wind.SolidBodyRotation(U), LatLon(*a), LatLon(*b))
    result = flightopt.solve(problem)
    assert result.success, result.message
    assert result["final_time"] == pytest.approx(_turning_frame_time(problem, U), rel=1e-10)


def test_a_formula_wind_gives_the_built_in_models_answer():
    a, b = ROUTES["Prague-New York"]
    built_in = ZermeloSphere(100.0, flightopt.wind.SolidBodyRotation(30.0), LatLon(*a), LatLon(*b))
    formula = replace(built_in, wind=flightopt.wind.LatLonExpression("30*cos(lat*pi/180)", "0"))
    T1, T2 = flightopt.solve(built_in)["final_time"], flightopt.solve(formula)["final_time"]
    assert T2 == pytest.approx(T1, rel=1e-10)


def _latlon_heading_rate(problem, lat, lon, psi, t=0.0):
    """ψ̇ of the steering law in latitude and longitude (problems.zermelo_sphere)."""
    V, R = problem.airspeed, problem.radius
    u, v, u_lat, u_lon, v_lat, v_lon = problem.wind.velocity_and_gradient(lat, lon, t)
    s, c, cl = math.sin(psi), math.cos(psi), math.cos(lat)
    return (s * c * v_lat + s * s * u_lat - (c * c * v_lon + s * c * u_lon) / cl) / R + math.tan(
        lat
    ) * (V * s + u * s * s + v * s * c) / R


def test_the_cartesian_steering_law_is_the_latitude_longitude_one():
    wind = flightopt.wind.LatLonExpression(
        "10*cos(lat*pi/180)*sin(lon*pi/180) + 3*sin(2*lat*pi/180)",
        "5*cos(lon*pi/90)*cos(lat*pi/180)",
    )
    problem = ZermeloSphere(30.0, wind, LatLon(0.0, 0.0), LatLon(1.0, 1.0))
    rhs = extremal_rhs(problem)
    rng = np.random.default_rng(7)
    for _ in range(20):
        lat, lon, psi = rng.uniform(-1.3, 1.3), rng.uniform(-3.1, 3.1), rng.uniform(0, 2 * math.pi)
        s = np.array([math.cos(lat) * math.cos(lon), math.cos(lat) * math.sin(lon), math.sin(lat)])
        east = np.array([-math.sin(lon), math.cos(lon), 0.0])
        north = np.cross(s, east)
        d = math.sin(psi) * east + math.cos(psi) * north
        out = np.array(rhs(0.0, *s, *d))
        ds, dd = out[:3], out[3:]
        # ψ = atan2(d·e, d·n): differentiate along the flow (e and n move with s)
        east_dot = np.array([-math.cos(lon), -math.sin(lon), 0.0]) * (
            (s[0] * ds[1] - s[1] * ds[0]) / (s[0] ** 2 + s[1] ** 2)
        )
        north_dot = np.cross(ds, east) + np.cross(s, east_dot)
        de, dn = d @ east, d @ north
        de_dot = dd @ east + d @ east_dot
        dn_dot = dd @ north + d @ north_dot
        psi_dot = (dn * de_dot - de * dn_dot) / (de * de + dn * dn)
        assert psi_dot == pytest.approx(_latlon_heading_rate(problem, lat, lon, psi), rel=1e-9)
        # and the position: φ̇ = (V cos ψ + v)/R
        _u, v = wind.velocity(lat, lon)
        lat_dot = ds[2] / math.cos(lat)
        assert lat_dot == pytest.approx((30.0 * math.cos(psi) + v) / problem.radius, rel=1e-12)


def test_a_route_close_to_the_pole_in_wind():
    problem = ZermeloSphere(
        50.0, flightopt.wind.SolidBodyRotation(20.0), LatLon(89.0, 0.0), LatLon(88.5, 170.0)
    )
    result = flightopt.solve(problem)
    assert result.success, result.message
    assert result["final_time"] == pytest.approx(_turning_frame_time(problem, 20.0), rel=1e-10)


def test_a_wrong_heading_fails_the_re_simulation():
    a, b = ROUTES["Prague-New York"]
    problem = ZermeloSphere(100.0, STILL, LatLon(*a), LatLon(*b))
    result = flightopt.solve(problem)
    law = result.control_laws["heading"]
    tampered = replace(result, control_laws={"heading": lambda t: law(t) + 1e-4})
    check = verify(problem, tampered)
    assert not check.passed and "misses the target" in check.message


SCENARIO = """
problem = "zermelo"
title = "Prague to New York in a zonal jet"
[frame]
kind = "sphere"
[vehicle]
airspeed = "100 m/s"
[wind]
model = "solid-body-rotation"
equatorial_speed = "20 m/s"
[start]
lat = 50.08
lon = 14.42
[target]
lat = 40.71
lon = -74.01
"""


def test_a_sphere_scenario_file():
    scenario = loads(SCENARIO)
    problem = scenario.problem
    assert isinstance(problem, ZermeloSphere) and problem.radius == 6_371_000.0
    result = flightopt.solve(problem)
    assert result.success and result.problem == "zermelo-sphere"
    assert result["final_time"] == pytest.approx(_turning_frame_time(problem, 20.0), rel=1e-10)


def test_the_command_line_solves_a_sphere_scenario(tmp_path):
    path = tmp_path / "route.toml"
    path.write_text(SCENARIO)
    out = subprocess.run(
        [sys.executable, "-m", "flightopt", "solve", str(path), "--json"],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert out.returncode == 0, out.stderr
    data = json.loads(out.stdout)
    assert data["status"] == "success"
    assert data["final_time"] > 0 and data["problem"] == "zermelo-sphere"


@pytest.mark.parametrize(
    "change, message",
    [
        ("[start]\nx = 1.0\ny = 2.0", "start.x: on the sphere give lat and lon"),
        ('[wind]\nmodel = "uniform"', "wind.model: is not a wind on the sphere"),
        ("[start]\nlat = 95.0\nlon = 0.0", "start.lat: must lie between -90 and 90 degrees"),
        ('[frame]\nkind = "sphere"\nradius = -1.0', "frame.radius: must be > 0"),
        ('[frame]\nkind = "torus"', "frame.kind: "),
    ],
)
def test_bad_sphere_scenarios_are_clear_errors(change, message):
    sections = {}
    for block in SCENARIO.split("\n["):
        head, _, body = block.partition("]")
        sections[head.strip("[")] = body
    name = change.split("]")[0].strip("[")
    sections[name] = change.split("]", 1)[1]
    text = "\n[".join(f"{k}]{v}" if i else k for i, (k, v) in enumerate(sections.items()))
    with pytest.raises(InvalidInputError, match=message.replace("(", r"\(").replace(")", r"\)")):
        loads(text)


def test_a_planar_wind_is_refused_on_the_sphere():
    with pytest.raises(InvalidInputError, match="must be a wind on the sphere"):
        ZermeloSphere(10.0, flightopt.wind.Uniform(1.0, 0.0), LatLon(0, 0), LatLon(1, 1))


def test_the_readme_forecast_route_is_the_one_computed():
    """The numbers README.md quotes for examples/zermelo_forecast.toml."""
    from pathlib import Path

    from flightopt.io.scenario import load

    root = Path(__file__).resolve().parents[1]
    readme = (root / "README.md").read_text(encoding="utf-8")
    problem = load(root / "examples" / "zermelo_forecast.toml").problem
    result = flightopt.solve(problem)
    assert result.success, result.message
    assert f"final time             {result['final_time']:.6f} s" in readme
    assert f"initial heading deg       {result['initial_heading_deg']:.6f} deg" in readme
    assert f"takes {result['final_time'] / 3600:.2f} h through the forecast" in readme
    assert f"against {problem.great_circle_time / 3600:.2f} h" in readme
