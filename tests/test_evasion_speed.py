"""Problem B of seed 003 — the path of least risk at one constant speed (Galyaev, Lysenko,
Yakhno 2022, §5; MODELS.md §5).

Checked by what does not use the closed form's algebra: the paper's printed numbers, the
system (5.1) integrated numerically (Lemma 1's equation, Lemma 2's integral, V0 by
shooting), scans of F(z) (Lemmas 4–5, Theorem 1), the independent re-simulation of
`verification.evasion`, and limits of the general case against the special cases.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

from flightopt.errors import InvalidInputError
from flightopt.problems.evasion import Evasion
from flightopt.problems.evasion_cases import CASES
from flightopt.result import Result, Status
from flightopt.solvers.closed_form import evasion_general as general
from flightopt.solvers.closed_form import evasion_region as region
from flightopt.solvers.closed_form import evasion_special as special
from flightopt.solvers.closed_form import evasion_speed as es
from flightopt.verification.evasion import verify

A, B, T = (50.0, 0.0), (-60.0, 180.0), 4.0
R_B = math.hypot(*B)
PHI_B = math.atan2(B[1], B[0])


def paper(nu_deg: float, winding="best") -> Evasion:
    return Evasion(A, B, T, math.radians(nu_deg), winding=winding)


def solved(problem: Evasion) -> Result:
    """Solve and verify (the verification must pass)."""
    result = es.solve(problem)
    assert result.status is Status.UNVERIFIED, result.message
    v = verify(problem, result)
    assert v.passed, v.message
    return result.with_verification(v)


def fly_51(nu, C, V0, sigma, s, r_a, t_end, t_eval=None):
    """The system (5.1) solved for (ρ̇, φ̇) with the root sign s of eq. 5.6 and integrated:
    (ρ̇, φ̇) = σC (cos ν, −sin ν) + s √(V0²/r² − C²) (sin ν, cos ν)."""

    def rhs(t, y):
        b = s * math.sqrt(max(V0 * V0 * math.exp(-2.0 * y[0]) - C * C, 0.0))
        return [
            sigma * C * math.cos(nu) + b * math.sin(nu),
            -sigma * C * math.sin(nu) + b * math.cos(nu),
        ]

    return solve_ivp(
        rhs,
        (0.0, t_end),
        [math.log(r_a), 0.0],
        method="DOP853",
        rtol=1e-12,
        atol=1e-13,
        t_eval=t_eval,
    )


def F_naive(z, nu, k):
    """F(z) of eq. 5.19 as printed (NaN where the logarithm's argument is ≤ 0)."""
    zh = np.arcsin(k * np.sin(z))
    with np.errstate(invalid="ignore", divide="ignore"):
        return (z - zh) * np.sin(nu) + np.cos(nu) * np.log(np.sin(nu + z) / np.sin(nu + zh))


# ---------------------------------------------------------------- the paper's numbers


def test_paper_example_geometry():
    q = es.solve(paper(12.0)).quantities
    assert abs(q["r_B"] - 189.737) <= 5e-4
    assert abs(q["rho_A"] - 3.912) <= 5e-4
    assert abs(q["rho_B"] - 5.2456) <= 5e-5
    assert abs(q["k_r"] - 0.2635) <= 5e-5


def test_paper_example_four_windings_fig7():
    found = {c["k"]: c for c in es.candidates(paper(12.0))}
    printed = {
        -1: (-4.3906, 2.217, 3),
        0: (1.8925, 0.911, 3),
        1: (8.1757, 0.3954, 4),
        2: (14.4589, 1.7017, 4),
    }
    for k, (angle, projection, decimals) in printed.items():
        assert abs(found[k]["target_angle"] - angle) <= 5e-5
        assert abs(found[k]["projection"] - projection) <= 0.5 * 10.0**-decimals
    assert [k for k, c in found.items() if c["in_working_region"]] == [1]
    assert found[-1]["exists"] is False  # k = −1 has no constant-speed path at ν = 12°
    json.dumps(es.candidates(paper(12.0)))  # JSON-ready


def test_paper_example_best_winding_figs8_9():
    r = solved(paper(12.0))
    assert r["winding"] == 1
    assert abs(r["target_angle"] - 8.1757) <= 5e-5
    assert abs(r["z_deg"] - -4.755) <= 5e-4
    assert abs(r["speed"] - 226.25) <= 5e-3
    assert abs(r["risk"] - 0.039) <= 5e-4
    assert r["risk"] == pytest.approx(r["spiral_risk"], rel=1e-14)
    assert abs(r["z_gr_deg"] - -52.089) <= 5e-4
    # Printed C = 0.09885 is the rounded projection 0.3954 over T = 4 (erratum): the
    # projection is 0.395359, C = 0.098840, and the flown risk gives the same C.
    assert abs(r["C"] - 0.09884) <= 5e-6 and abs(r["C"] - 0.09885) > 5e-6
    flown = r.verification.trajectory.states["risk"][-1]
    assert math.sqrt(flown / T) == pytest.approx(0.0988397, abs=1e-7)


def test_paper_example_winding_k0_fig10():
    r = solved(paper(12.0, 0))
    assert abs(r["risk"] - 0.2075) <= 5e-5
    assert abs(r["spiral_risk"] - 0.2075) <= 5e-5


def test_paper_example_nu0_fig11():
    r = solved(paper(0.0, -1))
    assert r.stats["case"] == "sin(nu)=0"
    assert abs(r["speed"] - 104.65) <= 5e-3
    assert abs(r["risk"] - 0.44463) <= 5e-6
    assert abs(r["existence_bound"] - 2.3565) <= 5e-5


def test_paper_example_nu0_no_path_through_k0_lemma7():
    r = es.solve(paper(0.0, 0))
    assert r.status is Status.INFEASIBLE
    assert "ctg(arcsin k_r) + arcsin k_r − π/2 = 2.3565 > |φ_B − φ_A| = 1.8925 (Lemma 7)" in (
        r.message
    )
    assert solved(paper(0.0)).quantities["winding"] == -1  # "best": the slowest path


def test_paper_example_cos0_lemma9_bound_and_erratum():
    """The bound π/2 − arcsin k_r = 1.304 < 1.8925 is right; 'no solution' is not: the
    slowest path circles on r = V0/C, and the circle through the sensor, A and B (eq.
    5.36 with the phase passing π/2) is another. Both re-fly to B with risk C²T."""
    problem = paper(90.0, 0)
    r = solved(problem)
    assert abs(r["existence_bound"] - 1.304) <= 5e-4
    assert r.stats["case"] == "cos(nu)=0, circling"
    C = 1.8925468811915387 / T
    assert r["speed"] == pytest.approx(C * R_B, rel=1e-14)
    assert "Lemma 9 finds no path" in r.message

    g = es.geometry(problem)
    dphi = g.phi_b - g.phi_a
    v_circle = special.circle_through_sensor_speed(g.r_a, g.r_b, dphi, T)
    assert v_circle == pytest.approx(105.207, abs=5e-4)
    u_a = math.atan2(g.r_a * math.sin(dphi), g.r_b - g.r_a * math.cos(dphi))
    assert u_a + dphi > 0.5 * math.pi  # the phase passes π/2: outside Lemma 9's class
    circle = special.Lemma9Path(g.r_a, g.r_b, dphi, T, v_circle, u_a, 0.0, T, 0.0, 0.0, "")
    _, law = es._trajectory(problem, g, circle)
    claim = Result(
        "evasion",
        "test",
        Status.UNVERIFIED,
        "",
        {**r.quantities, "speed": v_circle},
        control_laws={"heading": law},
    )
    v = verify(problem, claim)
    assert v.passed, v.message


@pytest.mark.parametrize("case", CASES, ids=[c.id for c in CASES])
def test_published_cases(case):
    result = es.solve(case.problem)
    for ref in case.references:
        value = result.quantities[ref.quantity]
        assert ref.agrees(value) or ref.agrees(value, with_corrected=True), (
            ref.quantity,
            value,
            ref.printed,
        )
        assert ref.agrees(value) is (ref.corrected is None)
    if result.status is Status.UNVERIFIED:
        assert verify(case.problem, result).passed


# ---------------------------------------------------------------- lemmas vs integration


@pytest.mark.parametrize("sigma,s", [(1, 1), (1, -1), (-1, 1), (-1, -1)])
def test_lemma1_and_lemma2_against_integrating_51(sigma, s):
    nu, C, V0, r_a = math.radians(25.0), 0.3, 40.0, 60.0
    t = np.linspace(0.0, 0.8, 9)
    sol = fly_51(nu, C, V0, sigma, s, r_a, t[-1], t_eval=t)
    assert sol.success
    w = np.arcsin(C * np.exp(sol.y[0]) / V0)
    # Lemma 1: dw/dτ = σ tan w ± tan ν (± = s), τ = C cos ν t, integrated on its own.
    lemma1 = solve_ivp(
        lambda tau, y: [sigma * math.tan(y[0]) + s * math.tan(nu)],
        (0.0, C * math.cos(nu) * t[-1]),
        [w[0]],
        t_eval=C * math.cos(nu) * t,
        method="DOP853",
        rtol=1e-12,
        atol=1e-13,
    )
    assert np.max(np.abs(lemma1.y[0] - w)) < 1e-10
    # Lemma 2, eq. 5.14: ±sin ν (w − w0) + σ cos ν ln(sin(ν ± σw)/sin(ν ± σw0)) = C t.
    lhs = s * math.sin(nu) * (w - w[0]) + sigma * math.cos(nu) * np.log(
        np.sin(nu + s * sigma * w) / np.sin(nu + s * sigma * w[0])
    )
    assert np.max(np.abs(lhs - C * t)) < 1e-10
    # eq. 3.5 along the flown path: Δρ cos ν − Δφ sin ν = σ C t.
    proj = (sol.y[0] - sol.y[0][0]) * math.cos(nu) - sol.y[1] * math.sin(nu)
    assert np.max(np.abs(proj - sigma * C * t)) < 1e-10


@pytest.mark.parametrize("winding", [1, 0, 2])
def test_V0_from_the_root_equals_shooting_on_51(winding):
    """Lemma 3 / Theorem 1: V0 = |C r_max / sin z| at the root of F(z) = σσ_r C T is the
    speed at which (5.1), flown from A with the root's signs, reaches r_B at T."""
    problem = paper(12.0, winding)
    r = es.solve(problem)
    g = es.geometry(problem)
    dphi = r["target_angle"] - g.phi_a
    P = g.d_rho * math.cos(g.nu) - dphi * math.sin(g.nu)
    sigma, C, z = math.copysign(1.0, P), abs(P) / T, math.radians(r["z_deg"])
    s = sigma * math.copysign(1.0, z)

    def miss(V0):
        sol = fly_51(g.nu, C, V0, sigma, s, g.r_a, T)
        return sol.y[0][-1] - math.log(g.r_b)

    V0 = r["speed"]
    shot = brentq(miss, 0.97 * V0, 1.03 * V0, xtol=1e-12, rtol=1e-13)
    assert shot == pytest.approx(V0, rel=1e-9)
    end = fly_51(g.nu, C, V0, sigma, s, g.r_a, T)
    assert end.y[1][-1] == pytest.approx(dphi, abs=1e-8)


@pytest.mark.parametrize(
    "nu_deg,k", [(12.0, 0.2635), (35.0, 0.5), (35.0, 0.8), (70.0, 0.99), (5.0, 0.05)]
)
def test_lemma4_domain_and_lemma5_monotone(nu_deg, k):
    nu = math.radians(nu_deg)
    z = np.linspace(-0.5 * np.pi, 0.5 * np.pi, 200001)
    finite = np.isfinite(F_naive(z, nu, k))
    right = z > -nu
    z_gr = -math.asin(math.sin(nu) / k) if k >= math.sin(nu) else -math.inf
    left = z < z_gr
    assert np.array_equal(finite, right | left)
    for part in (right, left):
        if part.sum() > 2:
            Fz = F_naive(z[part], nu, k)
            assert np.all(np.diff(Fz) > 0)  # sin ν > 0: increasing (Lemma 5)
            # Lemma 5's derivative against central differences.
            zz = z[part][::997]
            zz = zz[(np.abs(zz + nu) > 1e-2) & (np.abs(zz - z_gr) > 1e-2)]
            zh = np.arcsin(k * np.sin(zz))
            dF = (
                np.cos(zz)
                * math.sin(nu)
                * (np.cos(zh) - k * np.cos(zz))
                / (np.sin(nu + zz) * np.sin(nu + zh))
            )
            h = 1e-6
            fd = (F_naive(zz + h, nu, k) - F_naive(zz - h, nu, k)) / (2 * h)
            assert np.allclose(dF, fd, rtol=1e-6, atol=1e-8)


@pytest.mark.parametrize("nu_deg", [5.0, 12.0, 35.0, 60.0])
def test_theorem1_ranges_of_the_two_parts_are_disjoint(nu_deg):
    nu = math.radians(nu_deg)
    for k in np.linspace(math.sin(nu) + 1e-3, 0.999, 25):
        top = F_naive(0.5 * np.pi, nu, k)
        bottom = F_naive(-0.5 * np.pi, nu, k)
        a = math.asin(k)
        delta = (math.pi - 2 * a) * math.sin(nu) + math.cos(nu) * math.log(
            math.sin(a - nu) / math.sin(a + nu)
        )  # eq. 5.22
        assert top - bottom == pytest.approx(delta, abs=1e-12)
        assert delta < 0  # F(−π/2) > F(π/2): at most one root (Theorem 1)


def test_general_root_is_the_root_of_the_printed_F():
    f = general.Frame(math.radians(12.0), 50.0, R_B, PHI_B + 2 * math.pi, T)
    root = general.solve_root(f)
    assert general.F_value(f, root.z) == pytest.approx(f.sigma_r * f.P, abs=1e-14)


def test_lemma7_against_integrating_523():
    """sin ν = 0: flying (5.23) at Lemma 7's V0 reaches B; the bound is eq. 5.27's least
    value (at z = π/2)."""
    problem = paper(0.0, -1)
    r = es.solve(problem)
    g = es.geometry(problem)
    C = abs(g.d_rho) / T
    sigma = 1.0
    s = sigma * math.copysign(1.0, math.radians(r["z_deg"]))
    end = fly_51(0.0, C, r["speed"], sigma, s, g.r_a, T)
    assert end.y[0][-1] == pytest.approx(math.log(g.r_b), abs=1e-10)
    assert end.y[1][-1] == pytest.approx(r["target_angle"] - g.phi_a, abs=1e-9)
    kr = g.r_a / g.r_b
    zh = math.asin(kr)
    assert special.lemma7_bound(g.r_a, g.r_b) == pytest.approx(
        1 / math.tan(zh) + zh - 1 / math.tan(0.5 * math.pi) - 0.5 * math.pi, abs=1e-14
    )


def test_lemma9_V0_equals_eq_536_and_flies_529():
    problem = Evasion(A, (100.0, 60.0), T, 0.5 * math.pi, winding=0)
    r = solved(problem)
    assert r.stats["case"] == "cos(nu)=0"
    g = es.geometry(problem)
    dphi = g.phi_b - g.phi_a
    assert r["speed"] == pytest.approx(
        special.circle_through_sensor_speed(g.r_a, g.r_b, dphi, T), rel=1e-13
    )
    C = abs(dphi) / T
    sigma = -math.copysign(1.0, dphi)
    s = sigma * math.copysign(1.0, math.radians(r["z_deg"]))
    end = fly_51(0.5 * math.pi, C, r["speed"], sigma, s, g.r_a, T)
    assert end.y[0][-1] == pytest.approx(math.log(g.r_b), abs=1e-10)


def test_circle_and_spiral_special_cases():
    circle = solved(Evasion((30.0, 40.0), (-50.0, 0.0), 3.0, 0.4))  # r_A = r_B = 50
    assert circle.stats["case"] == "circle"
    turned = circle["target_angle"] - math.atan2(40.0, 30.0)
    assert circle["speed"] == pytest.approx(50.0 * abs(turned) / 3.0, rel=1e-14)
    nu = 0.7
    d_rho = math.log(3.0)
    dphi = d_rho / math.tan(nu)  # C = 0
    spiral = solved(
        Evasion((10.0, 0.0), (30 * math.cos(dphi), 30 * math.sin(dphi)), 2.0, nu, winding=0)
    )
    assert spiral.stats["case"] == "spiral"
    assert spiral["risk"] == 0.0
    assert spiral["speed"] == pytest.approx(20.0 * math.hypot(1, dphi / d_rho) / 2.0, rel=1e-12)


# ---------------------------------------------------------------- continuity


def _speed(nu, B=B, winding=0):
    return es.solve(Evasion(A, B, T, nu, winding=winding)).quantities["speed"]


@pytest.mark.parametrize("winding", [-1, 2])
def test_continuity_nu_to_0(winding):
    v0 = _speed(0.0, winding=winding)
    slope = abs(_speed(1e-6, winding=winding) - v0) / 1e-6
    for d in (1e-13, 1e-12, 1e-10, 1e-8, -1e-8):
        assert abs(_speed(d, winding=winding) - v0) <= 2 * slope * abs(d) + 1e-13 * v0


@pytest.mark.parametrize("target,winding", [((100.0, 60.0), 0), (B, 0)])
def test_continuity_nu_to_90(target, winding):
    """Lemma 9's side (|Δφ| ≤ π/2 − arcsin k_r) from both sides of 90°; beyond the bound
    from below only, where the general path lingers on the circle at r_max and tends to
    the circling path."""
    v0 = _speed(0.5 * math.pi, target, winding)
    slope = abs(_speed(0.5 * math.pi - 1e-6, target, winding) - v0) / 1e-6
    sides = (1.0, -1.0) if target != B else (1.0,)
    for d in (1e-13, 1e-12, 1e-10, 1e-8):
        for side in sides:
            v = _speed(0.5 * math.pi - side * d, target, winding)
            assert abs(v - v0) <= 2 * slope * d + 1e-13 * v0


def test_continuity_C_to_0_and_rB_to_rA():
    nu, d_rho = 0.7, math.log(3.0)
    for eps in (1e-12, 1e-9, 1e-6):
        dphi = d_rho / math.tan(nu) * (1 + eps)
        p = Evasion((10.0, 0.0), (30 * math.cos(dphi), 30 * math.sin(dphi)), 2.0, nu, winding=0)
        r = solved(p)
        assert r["speed"] == pytest.approx(20.0 * math.hypot(1, dphi / d_rho) / 2.0, rel=3 * eps)
    for eps in (1e-13, 1e-10, 1e-7):
        p = Evasion((50.0, 0.0), (0.0, 50.0 * (1 + eps)), 2.0, 0.3, winding=0)
        r = solved(p)
        assert r["speed"] == pytest.approx(50.0 * 0.5 * math.pi / 2.0, rel=3 * eps)


def test_reduction_of_nu_modulo_pi_and_mirror():
    v = _speed(math.radians(12.0), winding=1)
    assert _speed(math.radians(12.0 + 180.0), winding=1) == pytest.approx(v, rel=1e-12)
    mirrored = Evasion(A, (B[0], -B[1]), T, math.radians(-12.0), winding=-1)
    assert es.solve(mirrored).quantities["speed"] == pytest.approx(v, rel=1e-12)


# ---------------------------------------------------------------- region (Lemma 10)


def test_region_boundaries_match_the_general_case():
    nu = math.radians(35.0)
    k = np.linspace(0.05, 0.95, 19)
    b = region.boundaries(nu, k)
    for i, kk in enumerate(k):
        top, bottom = general.boundary_values(general.Frame(nu, 1.0, kk, 0.0, 1.0))
        assert b["phi1"][i] == pytest.approx(top, abs=1e-13)
        assert (np.isnan(b["phi2"][i]) and np.isnan(bottom)) or b["phi2"][i] == pytest.approx(
            bottom, abs=1e-13
        )
    assert np.allclose(
        region.boundaries(0.0, k)["phi1"], [-special.lemma7_bound(1.0, kk) for kk in k], atol=1e-14
    )


def test_region_agrees_with_solving():
    rng = np.random.default_rng(3)
    checked = 0
    for _ in range(400):
        nu = float(rng.choice([rng.uniform(-3.2, 3.2), 0.0, 0.5 * math.pi]))
        ratio, dphi = 10 ** rng.uniform(-1.5, 1.5), rng.uniform(-9.0, 9.0)
        b = region.boundaries(nu, min(ratio, 1 / ratio))
        theta = np.array([dphi, -dphi])
        if np.nanmin(np.abs(np.concatenate([theta - b["phi1"], theta - b["phi2"]]))) < 1e-9:
            continue  # on a boundary: rounding decides
        pb = dphi
        target = (50 * ratio * math.cos(pb), 50 * ratio * math.sin(pb))
        k = round((dphi - math.atan2(target[1], target[0])) / (2 * math.pi))
        r = es.solve(Evasion((50.0, 0.0), target, 1.0, nu, winding=k))
        assert bool(region.exists(nu, ratio, dphi)) is (r.status is Status.UNVERIFIED), (
            nu,
            ratio,
            dphi,
            r.message,
        )
        checked += 1
    assert checked > 350


def test_region_grid_and_working_winding():
    x = np.linspace(-300.0, 300.0, 200)  # no node at the sensor
    X, Y = np.meshgrid(x, x)
    ratio, phi = np.hypot(X, Y) / 50.0, np.arctan2(Y, X)
    nu = math.radians(35.0)
    d = region.working_angle(nu, ratio, phi)
    center = np.log(ratio) / math.tan(nu)
    assert np.all(np.abs(d - center) <= math.pi + 1e-12)
    mask = region.exists(nu, ratio, d)
    assert mask.shape == X.shape and 0.1 < mask.mean() < 0.99
    assert region.exists(0.5 * math.pi, ratio, d).all()
    strict = region.exists(
        0.5 * math.pi, ratio, region.working_angle(0.5 * math.pi, ratio, phi), strict_lemma9=True
    )
    # Fig. 15: outside r_A the paper's region is the half-plane x ≥ r_A.
    outside = ratio > 1.01
    assert np.array_equal(strict[outside], (X >= 50.0)[outside])


# ---------------------------------------------------------------- random geometries


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    r_a=st.floats(1.0, 1000.0),
    log_ratio=st.floats(-3.0, 3.0),
    phi_a=st.floats(-math.pi, math.pi),
    dphi=st.floats(-10.0, 10.0),
    nu=st.floats(-math.pi, math.pi),
    log_t=st.floats(-1.0, 2.0),
    best=st.booleans(),
)
def test_random_geometries_with_a_path_pass_verification(
    r_a, log_ratio, phi_a, dphi, nu, log_t, best
):
    r_b = r_a * math.exp(log_ratio)
    start = (r_a * math.cos(phi_a), r_a * math.sin(phi_a))
    target = (r_b * math.cos(phi_a + dphi), r_b * math.sin(phi_a + dphi))
    assume(math.hypot(target[0] - start[0], target[1] - start[1]) > 1e-6 * r_a)
    k = round((phi_a + dphi - math.atan2(target[1], target[0])) / (2 * math.pi))
    problem = Evasion(start, target, 10.0**log_t, nu, winding="best" if best else k)
    result = es.solve(problem)
    assume(result.status is Status.UNVERIFIED)
    assume(abs(result["target_angle"]) < 200.0)
    v = verify(problem, result)
    assert v.passed, v.message


def test_verification_catches_a_wrong_speed():
    problem = paper(12.0)
    r = es.solve(problem)
    wrong = Result(
        "evasion",
        "test",
        Status.UNVERIFIED,
        "",
        {**r.quantities, "speed": r["speed"] * (1 + 1e-6)},
        control_laws=r.control_laws,
    )
    assert not verify(problem, wrong).passed


# ---------------------------------------------------------------- inputs


@pytest.mark.parametrize(
    "kwargs,key",
    [
        ({"target": A}, "target"),
        ({"start": (0.0, 0.0)}, "start"),
        ({"target": (1.0, 2.0), "sensor": (1.0, 2.0)}, "target"),
        ({"duration": 0.0}, "duration"),
        ({"duration": -1.0}, "duration"),
        ({"duration": math.nan}, "duration"),
        ({"nu": math.nan}, "nu"),
        ({"start": (math.nan, 0.0)}, "start.x"),
        ({"target": (1.0, math.inf)}, "target.y"),
        ({"winding": 1.5}, "winding"),
        ({"winding": True}, "winding"),
        ({"mode": "fast"}, "mode"),
        ({"mode": "speed-on-path"}, "path"),
        ({"start": "A"}, "start"),
    ],
)
def test_bad_inputs_are_named(kwargs, key):
    args = {"start": A, "target": B, "duration": T, "nu": 0.2, **kwargs}
    with pytest.raises(InvalidInputError) as err:
        Evasion(**args)
    assert err.value.key == key


def test_applies_only_to_constant_speed():
    assert es.applies(paper(12.0)) is None
    other = Evasion(A, B, T, 0.2, mode="speed-on-path", path=object())
    assert "constant-speed" in es.applies(other)


def test_evasion_figure_draws_every_winding_and_the_path_found():
    """The figure's data: one spiral per candidate winding, the path found as solved,
    and F(z) with its root at the solution's z (the paper's Figs. 6 and 8)."""
    import numpy as np

    import flightopt
    from flightopt.io.scenario import load
    from flightopt.plotting import evasion_figure
    from flightopt.solvers.closed_form.evasion_speed import candidates

    scenario = load("examples/evasion_paper.toml")
    result = flightopt.solve(scenario.problem)
    fig = evasion_figure(result, scenario.problem)
    plane, _, fz = fig.axes
    labels = [line.get_label() for line in plane.get_lines()]
    assert sum(label.startswith("spiral k = ") for label in labels) == len(
        candidates(scenario.problem)
    )
    found = plane.get_lines()[labels.index("path found")]
    assert np.array_equal(found.get_xdata(), result.trajectory["x"])
    root = fz.get_lines()[1]
    assert root.get_xdata()[0] == result["z_deg"]
