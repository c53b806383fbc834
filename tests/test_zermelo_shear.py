"""Closed-form minimum time in the linear shear current u = −rate·y (MODELS.md §4, seed 000).

Besides invariances (shift in x, mirror in y, scaling), answers are checked by what does
not use the closed form's algebra: a published number, the seed's symmetry result, an ODE
re-simulation of the heading law, or a root count from the seed's own parametrisation
(a scan over the final heading).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from scipy.integrate import solve_ivp

from flightopt.solvers.closed_form import zermelo_shear as zs

BRANCH = (-0.5 * math.pi, 1.5 * math.pi)


def fly(x0, y0, heading, T, airspeed, rate):
    """Re-simulate the heading law β(t) from (x0, y0) for T: ẋ = V cos β − rate·y,
    ẏ = V sin β (only the position is integrated; β(t) is tan β_s + rate·t)."""
    beta = zs.heading_law(heading, rate)

    def rhs(t, p):
        b = float(beta(t))
        return [airspeed * math.cos(b) - rate * p[1], airspeed * math.sin(b)]

    sol = solve_ivp(rhs, (0.0, T), [x0, y0], method="DOP853", rtol=1e-12, atol=1e-12)
    assert sol.success
    return sol.y[:, -1]


def heading_scan_count(xs, ys, xt, yt, airspeed, rate, n=20001):
    """Number of extremals by the seed's parametrisation (eqs. 5, 7 with a target at
    (xt, yt)), independent of the module's root finder: scan β_e on a grid in each
    branch, eliminate β_s with the y equation (two signs of tan β_s), count sign
    changes of the x equation between finite neighbours with T > 0 (rate > 0). The two
    signs of tan β_s meet where |sec β_s| = 1 (tan β_s = 0): a root there shows as
    opposite signs of the two curves at the last grid point before the gap."""
    h = airspeed / rate
    count = 0
    for lo in BRANCH[0], 0.5 * math.pi:
        be = np.linspace(lo, lo + math.pi, n)[1:-1]
        sec_e, tan_e = 1 / np.cos(be), np.tan(be)
        sec_s = sec_e + (ys - yt) / h
        ok = (np.sign(sec_s) == np.sign(sec_e)) & (np.abs(sec_s) >= 1)
        curves = []
        for sign in (1.0, -1.0):
            with np.errstate(invalid="ignore"):
                tan_s = np.where(ok, sign * np.sqrt(sec_s**2 - 1), np.nan)
            L_e = np.log(np.abs(sec_e + tan_e))
            L_s = np.log(np.abs(sec_s + tan_s))
            bracket = L_e - L_s + (sec_s - 2 * sec_e) * tan_s + tan_e * sec_e
            x = xt - 0.5 * h * bracket + yt * (tan_e - tan_s) - xs
            x = np.where((tan_e - tan_s) / rate > 0, x, np.nan)  # T > 0 only
            change = np.sign(x[:-1]) * np.sign(x[1:]) < 0
            count += int(change.sum())
            curves.append(x)
        edge = np.zeros_like(ok)
        edge[:-1] |= ok[:-1] & ~ok[1:]
        edge[1:] |= ok[1:] & ~ok[:-1]
        count += int(np.sum(edge & (np.sign(curves[0]) * np.sign(curves[1]) < 0)))
    return count


def test_betts_example_10_148():
    """Betts, Practical Methods for Optimal Control, Example 10.148 (from Bryson & Ho):
    V = 1, h = 1, start (3.5, −1.8), target (0, 0). Betts prints T = 5.26493205 and the
    headings 105.51° → 238.96°. The exact value is 5.2649320659 (MODELS.md §4; 50-digit
    mpmath polish of the same root: 5.264932065914256568): Betts' discretised NLP is
    1.6e-8 low, so his print agrees to 7 decimals, not to its 8th."""
    r = zs.minimum_time(3.5, -1.8, 0.0, 0.0, 1.0, 1.0)
    T = float(r["final_time"])
    assert T == pytest.approx(5.264932065914257, rel=1e-14)
    assert abs(T - 5.2649320659) < 0.5e-10
    assert abs(T - 5.26493205) < 0.5e-7
    assert round(math.degrees(r["initial_heading"]) % 360, 2) == 105.51
    assert round(math.degrees(r["final_heading"]) % 360, 2) == 238.96
    assert r["reachable"] and r["n_extremals"] == 1
    assert np.hypot(*fly(3.5, -1.8, float(r["initial_heading"]), T, 1.0, 1.0)) < 1e-9


@pytest.mark.parametrize("x_start", [-7.0, -2.5, -0.3, 0.4, 1.0, 3.0, 9.0])
@pytest.mark.parametrize(("airspeed", "rate"), [(1.0, 1.0), (2.0, 0.5)])
def test_seed_symmetry_for_start_on_the_x_axis(x_start, airspeed, rate):
    """Seed 000 eqs. 10–16: for y_s = 0 (target origin) β_e = −β_s (same branch, so
    mod 2π) and T = (2h/V) tan β_e."""
    r = zs.minimum_time(x_start, 0.0, 0.0, 0.0, airspeed, rate)
    bs, be, T = (float(r[k]) for k in ("initial_heading", "final_heading", "final_time"))
    assert math.remainder(be + bs, 2 * math.pi) == pytest.approx(0.0, abs=1e-13)
    assert math.cos(bs) * math.cos(be) > 0
    h = airspeed / rate
    assert T == pytest.approx(2 * h / airspeed * math.tan(be), rel=1e-13)
    # Upstream or downstream: the heading has the x direction of the target.
    assert math.copysign(1.0, math.cos(bs)) == -math.copysign(1.0, x_start)


STARTS = [(x, y) for x in (-4.0, -1.0, 2.5) for y in (-2.7, -0.4, 1.1, 3.3)]
TARGETS = [(0.0, 0.0), (1.5, -2.0), (-2.0, 2.5), (3.0, 4.0)]


@pytest.mark.parametrize("target", TARGETS)
@pytest.mark.parametrize(("airspeed", "rate"), [(1.3, 0.7), (1.0, -1.0)])
def test_heading_law_re_simulated_lands_on_target(target, airspeed, rate):
    """solve_ivp (DOP853, rtol 1e-12) of the heading law from the found β_s for the
    found T ends within 1e-8 of the target; the headings obey the branch rule."""
    xs, ys = np.array(STARTS).T
    r = zs.minimum_time(xs, ys, *target, airspeed, rate)
    assert r["reachable"].all()
    bs, be, T = r["initial_heading"], r["final_heading"], r["final_time"]
    assert np.all((bs >= BRANCH[0]) & (bs < BRANCH[1]) & (be >= BRANCH[0]) & (be < BRANCH[1]))
    assert np.all(np.cos(bs) * np.cos(be) > 0) and np.all(T > 0)
    for i in range(len(xs)):
        end = fly(xs[i], ys[i], bs[i], T[i], airspeed, rate)
        assert np.hypot(*(end - target)) < 1e-8, (xs[i], ys[i], target)
        # The end heading is the law's value at T.
        assert float(zs.heading_law(bs[i], rate)(T[i])) == pytest.approx(be[i], abs=1e-9)


def test_path_matches_the_re_simulation():
    """The analytic x(t), y(t) (from eqs. 4–7 integrated from the start) against the ODE."""
    xs, ys, target, V, rate = -1.0, 1.1, (1.5, -2.0), 1.3, 0.7
    r = zs.minimum_time(xs, ys, *target, V, rate)
    T, bs = float(r["final_time"]), float(r["initial_heading"])
    t = np.linspace(0.0, T, 9)
    x, y = zs.path(xs, ys, bs, T, V, rate, t)
    for k in range(1, len(t)):
        assert np.hypot(*(fly(xs, ys, bs, t[k], V, rate) - (x[k], y[k]))) < 1e-9
    assert np.hypot(x[-1] - target[0], y[-1] - target[1]) < 1e-12
    x_late, y_late = zs.path(xs, ys, bs, T, V, rate, 2 * T)  # clipped at the target
    assert (x_late, y_late) == (x[-1], y[-1])


def test_fastest_of_several_extremals_is_returned():
    """Start (−4, −4h), target (6, −4h), V = rate = 1. Down there the current (+4V)
    outruns the vehicle; three extremals reach the target: riding the current (T ≈ 1.95,
    heading −44°) and two in the other branch (heading between 90° and 270°) that turn
    back against it (T ≈ 3.95, 11.50). Several extremals need |y_T| > h and |y_s| > h on
    one side (MODELS.md §4 generalised, module docstring); each one is flown by the ODE."""
    args = (-4.0, -4.0, 6.0, -4.0, 1.0, 1.0)
    e = zs.extremals(*args)
    assert e["n_extremals"] == 3 == heading_scan_count(*args)
    T = e["final_time"]
    assert np.all(np.diff(T) > 0)
    assert T == pytest.approx([1.94530813, 3.95253491, 11.49531401], abs=1e-8)
    for Tk, bk in zip(T, e["initial_heading"], strict=True):
        assert np.hypot(*(fly(*args[:2], bk, Tk, 1.0, 1.0) - args[2:4])) < 1e-8
    r = zs.minimum_time(*args)
    assert r["n_extremals"] == 3
    assert r["final_time"] == T[0] and r["initial_heading"] == e["initial_heading"][0]
    assert math.cos(r["initial_heading"]) > 0  # rides the current


def test_extremal_count_agrees_with_a_heading_scan():
    """On random cases in a box where the current reaches 5V, the number of extremals
    equals the count from the seed's parametrisation scanned in β_e."""
    rng = np.random.default_rng(20240517)
    xs, ys, xt, yt = rng.uniform(-5, 5, (4, 80))
    n = zs.extremals(xs, ys, xt, yt, 1.0, 1.0)["n_extremals"]
    scan = [heading_scan_count(*c, 1.0, 1.0) for c in zip(xs, ys, xt, yt, strict=True)]
    assert n.tolist() == scan
    assert set(scan) == {1, 3}


def test_no_target_is_unreachable_with_airspeed():
    """The brief expected unreachable targets where the current sweeps the vehicle away.
    There are none for V > 0: the vehicle can always change height at V and pick the
    height whose current carries it the right way (in the module's terms: as T → |Δy|
    both branches end at the straight-±y drift, as T → ∞ they diverge to ±∞ in x, so one
    of them crosses the target). Here the current at the start is 8V against a target
    20h upstream; it is reached, and the ODE confirms it."""
    r = zs.minimum_time(0.0, 8.0, 20.0, 8.0, 1.0, 1.0)
    assert r["reachable"] and r["n_extremals"] == 1
    end = fly(0.0, 8.0, float(r["initial_heading"]), float(r["final_time"]), 1.0, 1.0)
    assert np.hypot(end[0] - 20.0, end[1] - 8.0) < 1e-8


def test_unreachable_drifter_and_invalid_input():
    """The genuine unreachable case is a vehicle without airspeed: the current sweeps it
    along y = y_s at −rate·y_s, so from (0, 1) with rate 1 it reaches (−3, 1) after 3 s
    and nothing upstream or off its line. Invalid input is unreachable too."""
    r = zs.minimum_time(0.0, 1.0, [-3.0, 3.0, -3.0, 0.0], [1.0, 1.0, 0.5, 1.0], 0.0, 1.0)
    assert r["reachable"].tolist() == [True, False, False, True]
    assert r["n_extremals"].tolist() == [1, 0, 0, 1]
    assert r["final_time"][[0, 3]].tolist() == [3.0, 0.0]
    assert np.isnan(r["final_time"][1:3]).all()
    assert not zs.minimum_time(0.0, -1.0, 3.0, -1.0, 0.0, 0.0)["reachable"]  # no wind either
    bad = zs.minimum_time([0.0, np.nan, 0.0], 0.0, 1.0, 1.0, [-1.0, 1.0, 1.0], [1.0, 1.0, np.inf])
    assert not bad["reachable"].any() and np.isnan(bad["final_time"]).all()


def test_batch_equals_elementwise_scalar_calls():
    rng = np.random.default_rng(7)
    xs, ys = rng.uniform(-5, 5, (2, 6, 5))
    xt, yt = rng.uniform(-5, 5, (2, 1, 5))
    V = rng.uniform(0.5, 2.0, (6, 1))
    rate = np.array([1.0, -0.8, 0.0, 2.0, 0.3, 1.0]).reshape(6, 1)
    xs[0, 0], ys[0, 0] = xt[0, 0], yt[0, 0]  # one start on the target
    r = zs.minimum_time(xs, ys, xt, yt, V, rate)
    assert r["final_time"].shape == (6, 5)
    for i in range(6):
        for j in range(5):
            one = zs.minimum_time(xs[i, j], ys[i, j], xt[0, j], yt[0, j], V[i, 0], rate[i, 0])
            for key in ("final_time", "initial_heading", "final_heading"):
                np.testing.assert_allclose(r[key][i, j], one[key], rtol=1e-14, atol=1e-15)
            assert r["reachable"][i, j] == one["reachable"]
            assert r["n_extremals"][i, j] == one["n_extremals"]


def test_still_air_start_on_target_and_straight_flight():
    # rate = 0: the straight line at airspeed, and tiny rates tend to it.
    r = zs.minimum_time(1.0, 2.0, 4.0, -2.0, 2.0, [0.0, 1e-9, 1e-200])
    assert r["final_time"] == pytest.approx([2.5] * 3, rel=1e-12)
    assert r["initial_heading"] == pytest.approx([math.atan2(-4, 3)] * 3, abs=1e-8)
    # start = target: T = 0, no heading needed.
    r = zs.minimum_time(2.0, -3.0, 2.0, -3.0, 1.0, 1.0)
    assert r["final_time"] == 0 and r["reachable"] and np.isnan(r["initial_heading"])
    # Straight down from y = 0 to −2 drifts to x = ∫t dt = 2: the extremal β ≡ −π/2.
    r = zs.minimum_time(0.0, 0.0, 2.0, -2.0, 1.0, 1.0)
    assert r["final_time"] == pytest.approx(2.0, rel=1e-14)
    assert r["initial_heading"] == pytest.approx(-0.5 * math.pi, abs=1e-7)
    x, y = zs.path(0.0, 0.0, r["initial_heading"], r["final_time"], 1.0, 1.0, 2.0)
    assert np.hypot(x - 2.0, y + 2.0) < 1e-12


@pytest.mark.parametrize("offset", [1e-3, 1e-7, -1e-7, -1e-3])
def test_targets_next_to_the_straight_flight(offset):
    """Targets just off the straight-down drift path need headings within a hair of
    ±π/2 (tan β large): still exact, by the ODE."""
    xs, ys, yt = 0.3, 1.7, -0.4
    xt = xs - abs(ys - yt) * (ys + yt) / 2 + offset
    r = zs.minimum_time(xs, ys, xt, yt, 1.0, 1.0)
    end = fly(xs, ys, float(r["initial_heading"]), float(r["final_time"]), 1.0, 1.0)
    assert np.hypot(end[0] - xt, end[1] - yt) < 1e-9
    assert r["final_time"] > abs(ys - yt)


@pytest.mark.parametrize("scale", [1e-6, 1e4])
def test_scale_invariance(scale):
    """Lengths ×k, times ×k with V fixed and rate ÷k: T scales by k to rounding."""
    base = zs.minimum_time(3.5, -1.8, 1.0, 0.5, 1.0, 1.0)
    r = zs.minimum_time(3.5 * scale, -1.8 * scale, scale, 0.5 * scale, 1.0, 1.0 / scale)
    assert r["final_time"] / scale == pytest.approx(base["final_time"], rel=1e-13)
    assert r["initial_heading"] == pytest.approx(base["initial_heading"], abs=1e-12)


coordinate = st.floats(-6.0, 6.0, allow_nan=False)


@settings(max_examples=200, deadline=None)
@given(coordinate, coordinate, coordinate, coordinate, st.floats(0.2, 3.0), st.floats(0.1, 3.0))
def test_invariances(xs, ys, xt, yt, airspeed, rate):
    """Shifting start and target in x changes nothing; mirroring y with rate → −rate
    mirrors the headings; T is at least the time to climb |y_s − y_T| at V."""
    r = zs.minimum_time(xs, ys, xt, yt, airspeed, rate)
    assert r["reachable"] and r["n_extremals"] in (1, 3)
    T = float(r["final_time"])
    assert T >= abs(ys - yt) / airspeed * (1 - 1e-12)
    assume((xt + 2.5) - (xs + 2.5) == xt - xs)  # the shift must not round the distance
    shifted = zs.minimum_time(xs + 2.5, ys, xt + 2.5, yt, airspeed, rate)
    assert float(shifted["final_time"]) == pytest.approx(T, rel=1e-9, abs=1e-12)
    mirror = zs.minimum_time(xs, -ys, xt, -yt, airspeed, -rate)
    assert float(mirror["final_time"]) == pytest.approx(T, rel=1e-12, abs=1e-14)
    if T > 0:
        diff = math.remainder(
            float(mirror["initial_heading"]) + float(r["initial_heading"]), 2 * math.pi
        )
        assert diff == pytest.approx(0.0, abs=1e-9)
