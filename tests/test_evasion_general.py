"""Seed 003's Problem 1 beyond the paper: any pattern G(β) and exponent μ, by collocation.

The paper's degenerate case (μ = 2, G = cos²(ν + β)) must give its exact minimal risk
C²·T, and the isotropic pattern the logarithmic spiral's (Δρ² + Δφ²)/T (or, for any μ,
T·(|Δw|/T)^μ: a straight line in (ρ, φ) at constant speed).
"""

from __future__ import annotations

import math

import pytest

import flightopt
from flightopt.models import radiation
from flightopt.problems.evasion import Evasion
from flightopt.problems.zermelo import Point

A, B, T = Point(50.0, 0.0), Point(-60.0, 180.0), 4.0


def general(nu_deg=12.0, pattern=radiation.DEGENERATE_PATTERN, exponent=2.0, winding=1):
    return Evasion(
        A,
        B,
        T,
        math.radians(nu_deg),
        winding=winding,
        mode="general",
        pattern=pattern,
        exponent=exponent,
    )


def _geometry(k):
    rho_a, phi_a = radiation.log_polar(A.x, A.y)
    rho_b, phi_b = radiation.log_polar(B.x, B.y)
    return float(rho_b - rho_a), float(phi_b + 2 * math.pi * k - phi_a)


@pytest.mark.parametrize("method", ["hermite-simpson", "radau"])
def test_degenerate_pattern_gives_the_papers_minimal_risk(method):
    r = flightopt.solve(general(), method)
    assert r.success, r.message
    d_rho, d_phi = _geometry(1)
    exact = radiation.spiral_risk(d_rho, d_phi, math.radians(12.0), T)
    assert r["risk"] == pytest.approx(exact, rel=1e-8)
    assert r["risk"] == pytest.approx(0.0390772, abs=5e-8)


def test_best_winding_of_the_degenerate_pattern_is_the_papers():
    r = flightopt.solve(general(winding="best"), "collocation")
    assert r.success, r.message
    assert r["winding"] == 1.0 and r["target_angle"] == pytest.approx(8.1757, abs=5e-5)


@pytest.mark.parametrize("exponent", [2.0, 3.0])
def test_isotropic_pattern_is_the_logarithmic_spiral(exponent):
    r = flightopt.solve(general(pattern="1", exponent=exponent, winding=0), "collocation")
    assert r.success, r.message
    d_rho, d_phi = _geometry(0)
    exact = T * (math.hypot(d_rho, d_phi) / T) ** exponent
    assert r["risk"] == pytest.approx(exact, rel=1e-8)


def test_a_lopsided_convex_pattern_still_flies_the_spiral():
    """The integrand depends on the velocity only: by the Euler–Lagrange equation the
    optimum is a straight line in (ρ, φ) at constant speed whenever s²·G(β) is convex
    in (ρ̇, φ̇), as it is for G = 1 + 0.8 cos(β − 0.5)."""
    lopsided = "1 + 0.8*cos(beta - 0.5)"
    hs = flightopt.solve(general(pattern=lopsided, winding=0), "hermite-simpson")
    lgr = flightopt.solve(general(pattern=lopsided, winding=0), "radau")
    assert hs.success and lgr.success, (hs.message, lgr.message)
    assert hs["risk"] == pytest.approx(hs["spiral_risk"], rel=1e-8)
    assert hs["risk"] == pytest.approx(lgr["risk"], rel=1e-8)


def test_pattern_formula_errors_are_named():
    with pytest.raises(flightopt.InvalidInputError, match=r"^pattern\.G: unknown name 'gamma'"):
        general(pattern="cos(gamma)")
