"""The data behind the report's figures: the arrays each interactive (plotly) figure
draws are the solution's own, whichever problem class; no image hashes."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

import flightopt
from flightopt.io import result_json
from flightopt.io.output import dumps, result_document
from flightopt.io.scenario import load
from flightopt.plotting import evasion_data, figure_kind
from flightopt.plotting.interactive import interactive_figure, verification_figure

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def _solved(name: str):
    scenario = load(EXAMPLES / name)
    return scenario, flightopt.solve(scenario.problem, scenario.method, **scenario.options)


@pytest.fixture(scope="module")
def landing():
    return _solved("soft_landing_resl_variable.toml")


@pytest.fixture(scope="module")
def zermelo():
    return _solved("zermelo_betts.toml")


@pytest.fixture(scope="module")
def evasion():
    return _solved("evasion_paper.toml")


@pytest.fixture(scope="module")
def collocation():
    return _solved("meditch_lander.toml")


def _trace(fig, name: str):
    matches = [t for t in fig.data if t.name == name]
    assert len(matches) == 1, [t.name for t in fig.data]
    return matches[0]


def _same(a, b) -> bool:
    return np.array_equal(np.asarray(a, dtype=float), np.asarray(b, dtype=float), equal_nan=True)


def test_landing_figure_draws_the_four_histories_and_the_switch(landing):
    scenario, result = landing
    fig = interactive_figure(result, scenario.problem)
    traj = result.trajectory
    labels = {"altitude": "altitude y (m)", "velocity": "velocity ẏ (m/s)"}
    labels |= {"mass": "mass m (kg)", "thrust": "thrust u·k (N)"}
    for name, label in labels.items():
        trace = _trace(fig, label)
        assert _same(trace.x, traj.t) and _same(trace.y, traj[name])
    switches = [s.x0 for s in fig.layout.shapes]
    assert switches == [result["switch_time"]] * 4  # one dashed line per panel


def test_zermelo_figure_draws_the_path_and_the_heading(zermelo):
    scenario, result = zermelo
    fig = interactive_figure(result, scenario.problem)
    traj = result.trajectory
    path = _trace(fig, "minimum-time path")
    assert _same(path.x, traj["x"]) and _same(path.y, traj["y"])
    heading = _trace(fig, "heading β")
    assert _same(heading.x, traj.t) and _same(heading.y, np.degrees(traj["heading"]))
    assert (_trace(fig, "start").x[0], _trace(fig, "target").x[0]) == (3.5, 0.0)
    wind = _trace(fig, "wind")  # arrows start on the grid and point along the wind
    xs, ys = np.asarray(wind.x, float).reshape(-1, 6), np.asarray(wind.y, float).reshape(-1, 6)
    u, v = scenario.problem.wind.velocity(xs[:, 0], ys[:, 0], 0.0)
    shaft = np.column_stack([xs[:, 1] - xs[:, 0], ys[:, 1] - ys[:, 0]])
    cross = shaft[:, 0] * np.broadcast_to(v, xs[:, 0].shape) - shaft[:, 1] * u
    assert np.allclose(cross, 0.0, atol=1e-12)


def test_evasion_figure_draws_the_spirals_the_speed_law_and_F(evasion):
    scenario, result = evasion
    fig = interactive_figure(result, scenario.problem)
    traj = result.trajectory
    found = _trace(fig, "path found")
    assert _same(found.x, traj["x"]) and _same(found.y, traj["y"])
    spirals = evasion_data.spirals(scenario.problem)
    assert [c["k"] for c, _, _ in spirals] == [-1, 0, 1, 2, 3]
    for c, x, y in spirals:
        trace = _trace(fig, f"spiral k = {c['k']}, R = {c['risk']:.4g}")
        assert _same(trace.x, x) and _same(trace.y, y)
    speed = _trace(fig, "speed")
    assert _same(speed.y, [result["speed"]] * 2)
    z_deg, values, root, at_root = evasion_data.f_curve(result, scenario.problem)
    curve = _trace(fig, "F(z)")
    assert _same(curve.x, z_deg) and _same(curve.y, values)
    marker = _trace(fig, "root z")
    assert (marker.x[0], marker.y[0]) == (result["z_deg"], at_root) and root == result["z_deg"]


def test_collocation_figure_draws_states_controls_costates_switching(collocation):
    scenario, result = collocation
    assert figure_kind(result, scenario.problem) == "collocation"
    fig = interactive_figure(result, scenario.problem)
    traj = result.trajectory
    arrays = {**traj.states, **traj.controls}
    arrays |= {f"λ_{n}": v for n, v in traj.costates.items()}
    arrays |= {f"σ_{n}": v for n, v in traj.switching.items()}
    assert traj.costates and traj.switching
    for name, values in arrays.items():
        trace = _trace(fig, name)
        assert _same(trace.x, traj.t) and _same(trace.y, values)
    (switch,) = traj.events.values()
    assert {s.x0 for s in fig.layout.shapes} == {switch}


def test_verification_figure_draws_each_error_and_tolerance(landing):
    _, result = landing
    v = result.verification
    fig = verification_figure(v)
    error, tolerance = fig.data
    assert list(error.x) == list(v.errors)
    assert _same(error.customdata, list(v.errors.values()))
    assert _same(tolerance.y, [v.tolerances[n] for n in v.errors])


@pytest.mark.parametrize("fixture", ["landing", "zermelo", "evasion", "collocation"])
def test_the_json_draws_the_same_figure(fixture, request):
    """`flightopt report result.json` sees what `solve --report` saw: the trajectory and
    the problem come back from the JSON exactly, and so does every plotted array."""
    scenario, result = request.getfixturevalue(fixture)
    data = json.loads(dumps(result_document(result, scenario, "x.toml")))
    back = result_json.result(data)
    again = result_json.scenario(data, EXAMPLES)
    for name in ("t", *result.trajectory.states, *result.trajectory.controls):
        assert _same(back.trajectory[name], result.trajectory[name])
    # JSON has no NaN: a quantity that is NaN (no bound to state) comes back absent.
    finite = {k: v for k, v in result.quantities.items() if v is not None and np.isfinite(v)}
    assert dict(back.quantities) == finite
    assert again.document == scenario.document and again.text == scenario.text
    assert figure_kind(back, again.problem) == figure_kind(result, scenario.problem)
    original = interactive_figure(result, scenario.problem)
    rebuilt = interactive_figure(back, again.problem)
    assert len(original.data) == len(rebuilt.data)
    for a, b in zip(original.data, rebuilt.data, strict=True):
        assert a.name == b.name and _same(a.x, b.x) and _same(a.y, b.y)
