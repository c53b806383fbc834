"""Problem B's special cases (paper §5.1, §5.3, §5.4), each with its existence condition.

All work in the reduced frame ν ∈ [0, π/2] (Remarks 4–5) and give a path object like
`evasion_trajectory.GeneralPath`: `case`, `C`, `speed` (V0), `z` (the paper's z, eq. 5.17;
NaN where it has none), `bound` (the existence condition's angle bound, or NaN), `note`,
and `state(t)` → r(t), φ(t) − φ_A, β(t) (β the angle of the velocity from the line from
the sensor, towards increasing φ).

- r_A = r_B: the circle at constant speed (eq. 5.2), V0 = r_A |Δφ| / T.
- C = 0: the logarithmic spiral, flown at any speed, so at the constant one
  V0 = |r_B − r_A| / (T |cos β|) (eqs. 5.3–5.4; tan β = Δφ/Δρ).
- sin ν = 0 (Lemmas 6–7): r = r_A e^{Δρ t/T} (eq. 5.24), φ from cot w + w (eq. 5.25);
  V0 from eq. 5.27, which has a root iff |Δφ| ≥ ctg(arcsin k_r) + arcsin k_r − π/2
  (eq. 5.28).
- cos ν = 0 (Lemmas 8–9): φ̇ = ±C (eq. 5.30) and r = (V0/C) sin u with u̇ = C (eq. 5.31):
  circles through the sensor, on which the polar angle turns uniformly. Lemma 9 keeps
  u on one side of π/2 (w = arcsin(C r/V0) monotone) and so needs |Δφ| ≤ π/2 − arcsin k_r
  (eq. 5.35); V0 is eq. 5.36. The paper concludes that beyond this bound no path exists.
  That is not so: at cos ν = 0 the radial speed vanishes on the circle r = V0/C, so a path
  may run along it (ṙ = 0, φ̇ = ±C, speed C·r = V0, risk rate still C²). The slowest
  constant-speed path, V0 = C·r_max, climbs along Lemma 8's arc to r_max and circles there
  for the remaining angle (or circles first and then descends, when r_A = r_max). It is the
  limit of the general case's unique path as ν → 90° from the side where that exists
  (F → −∞ there as the path lingers on the circle at r_max). The circle through the sensor,
  A and B (eq. 5.36 for any |Δφ| < π, u passing π/2) is another; its speed is reported.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.optimize import brentq

from .evasion_general import Infeasible

_EPS = np.finfo(float).eps


class CirclePath:
    """r_A = r_B: the circle r = r_A, φ linear in t (eq. 5.2)."""

    case = "circle"
    z = math.nan
    bound = math.nan
    note = "r_A = r_B: the circle at constant speed (eq. 5.2)"

    def __init__(self, r_a: float, dphi: float, T: float, C: float) -> None:
        self.r_a, self.dphi, self.T, self.C = r_a, dphi, T, C
        self.speed = r_a * abs(dphi) / T

    def state(self, t):
        t = np.clip(np.asarray(t, dtype=float), 0.0, self.T)
        r = np.full(t.shape, self.r_a)
        beta = np.full(t.shape, math.copysign(0.5 * math.pi, self.dphi))
        return r, self.dphi * t / self.T, beta


class SpiralPath:
    """C = 0: the logarithmic spiral ρ − ρ_A = (Δρ/Δφ)(φ − φ_A) at constant speed; r is
    linear in t (eqs. 5.3–5.4)."""

    case = "spiral"
    C = 0.0
    z = 0.0
    bound = math.nan
    note = "C = 0: the logarithmic spiral at constant speed (eqs. 5.3–5.4)"

    def __init__(self, r_a: float, r_b: float, dphi: float, T: float) -> None:
        self.r_a, self.r_b, self.dphi, self.T = r_a, r_b, dphi, T
        self.d_rho = math.log1p((r_b - r_a) / r_a)
        self.beta = math.atan2(dphi, self.d_rho)
        self.speed = abs(r_b - r_a) / (T * abs(math.cos(self.beta)))

    def state(self, t):
        t = np.clip(np.asarray(t, dtype=float), 0.0, self.T)
        r = self.r_a + (self.r_b - self.r_a) * t / self.T
        dphi = (self.dphi / self.d_rho) * np.log(r / self.r_a)
        return r, dphi, np.full(t.shape, self.beta)


def ratios(r_a: float, r_b: float) -> tuple[float, float]:
    """k_r = r_min/r_max and 1 − k_r², the latter without cancellation when r_A ≈ r_B."""
    r_max = max(r_a, r_b)
    d = abs(r_b - r_a) / r_max
    return min(r_a, r_b) / r_max, d * (2.0 - d)


def lemma7_bound(r_a: float, r_b: float) -> float:
    """ctg(arcsin k_r) + arcsin k_r − π/2 (eq. 5.28) = x − atan x, x = ctg(arcsin k_r)."""
    k_r, omk2 = ratios(r_a, r_b)
    x = math.sqrt(omk2) / k_r
    if x < 1e-2:  # x³/3 − x⁵/5 + x⁷/7 − …, truncated below 1e-19 of the sum
        x2 = x * x
        return x * x2 * (1.0 / 3.0 - x2 * (1.0 / 5.0 - x2 / 7.0))
    return x - math.atan(x)


def _z_minus_zh(z: float, k_r: float, omk2: float) -> float:
    """z − ẑ = arcsin(sin z (1 − k_r²)/(cos ẑ + k_r cos z)), ẑ = arcsin(k_r sin z)."""
    sz = math.sin(z)
    szh = k_r * sz
    czh = math.sqrt((1.0 - szh) * (1.0 + szh))
    return math.asin(sz * omk2 / (czh + k_r * math.cos(z)))


def _lemma7_lhs(z: float, k_r: float, omk2: float) -> float:
    """ctg ẑ + ẑ − ctg z − z (eq. 5.27) as sin(z − ẑ)/(sin z sin ẑ) − (z − ẑ)."""
    sz = math.sin(z)
    dz = _z_minus_zh(z, k_r, omk2)
    return math.sin(dz) / (sz * k_r * sz) - dz


class Lemma7Path:
    """sin ν = 0 (Lemma 6): r = r_A exp(Δρ t/T), φ − φ_A = ±(f(w) − f(w_A)),
    f(w) = ctg w + w, w = arcsin(C r/V0) (eqs. 5.24–5.25)."""

    case = "sin(nu)=0"
    note = "sin ν = 0: Lemmas 6–7 (eqs. 5.24–5.28)"

    def __init__(self, r_a, r_b, dphi, T, z, bound) -> None:
        self.r_a, self.r_b, self.dphi, self.T = r_a, r_b, dphi, T
        self.d_rho = math.log1p((r_b - r_a) / r_a)
        self.C = abs(self.d_rho) / T
        self.speed = self.C * max(r_a, r_b) / math.sin(z)
        self.z = z if dphi * self.d_rho > 0 else -z  # Φ(z) = θ = −σ_r Δφ: sign(z) = −sign θ
        self.bound = bound
        self.w_a = math.asin(min(self.C * r_a / self.speed, 1.0))
        # f = ctg w + w falls as w (and r) grows; κ = ±1 makes φ(T) − φ_A = Δφ.
        self.kappa = math.copysign(1.0, dphi) * (1.0 if r_b < r_a else -1.0)

    def state(self, t):
        t = np.clip(np.asarray(t, dtype=float), 0.0, self.T)
        e = np.expm1(self.d_rho * t / self.T)  # r/r_A − 1
        r = self.r_a * (1.0 + e)
        w = np.arcsin(np.minimum(self.C * r / self.speed, 1.0))
        wa = self.w_a
        sa, ca = math.sin(wa), math.cos(wa)
        # sin w = (1 + e) sin w_A, so sin(w − w_A) = sin w_A·e·[cos w_A + sin² w_A (2 + e)
        # /(cos w_A + cos w)] and ctg w − ctg w_A = −sin(w − w_A)/(sin w sin w_A): no
        # cancellation near t = 0 nor when w stays small (r_A ≈ r_B).
        s_dw = sa * e * (ca + sa * sa * (2.0 + e) / (ca + np.cos(w)))
        dw = np.arcsin(s_dw)
        f = -s_dw / (np.sin(w) * sa) + dw
        dphi = self.kappa * f
        beta = np.arctan2(
            math.copysign(1.0, self.dphi) * np.cos(w), np.sign(self.d_rho) * np.sin(w)
        )
        return r, dphi, beta


def lemma7(r_a: float, r_b: float, dphi: float, T: float) -> Lemma7Path | Infeasible:
    """sin ν = 0: the root z ∈ (0, π/2] of eq. 5.27, or Lemma 7's violated condition."""
    k_r, omk2 = ratios(r_a, r_b)
    bound = lemma7_bound(r_a, r_b)
    target = abs(dphi)
    if target < bound:
        return Infeasible(
            "no constant-speed path: ctg(arcsin k_r) + arcsin k_r − π/2 = "
            f"{bound:.4f} > |φ_B − φ_A| = {target:.4f} (Lemma 7)",
            bound,
        )
    if target == bound:
        z = 0.5 * math.pi
    else:
        lo = 0.25 * math.pi
        # The left side falls from +∞ at z → 0 (like (1/k_r − 1)/z) to the bound at π/2.
        while _lemma7_lhs(lo, k_r, omk2) <= target:
            lo *= 0.5
        z = brentq(
            lambda z: _lemma7_lhs(z, k_r, omk2) - target,
            lo,
            0.5 * math.pi,
            xtol=1e-300,
            rtol=4 * _EPS,
        )
    return Lemma7Path(r_a, r_b, dphi, T, z, bound)


def lemma9_bound(r_a: float, r_b: float) -> float:
    """π/2 − arcsin k_r (eq. 5.35) = atan2(√(1 − k_r²), k_r)."""
    k_r, omk2 = ratios(r_a, r_b)
    return math.atan2(math.sqrt(omk2), k_r)


def circle_through_sensor_speed(r_a: float, r_b: float, dphi: float, T: float) -> float:
    """V0 of the circle through the sensor, A and B flown with φ̇ = Δφ/T (eq. 5.36):
    (|Δφ|/T)·|AB|/sin|Δφ| (chord over the sine of the inscribed angle); NaN unless
    0 < |Δφ| < π."""
    a = abs(dphi)
    if not 0.0 < a < math.pi:
        return math.nan
    chord = math.sqrt(r_a * r_a - 2.0 * r_a * r_b * math.cos(a) + r_b * r_b)
    return a / T * chord / math.sin(a)


class Lemma9Path:
    """cos ν = 0 (Lemma 8): φ − φ_A = sgn·C t, r = (V0/C) sin u, β = sgn·u (eqs. 5.30–5.31),
    with u̇ = C except while u rests at π/2 (the circle r = V0/C) for `pause` seconds."""

    note = "cos ν = 0: Lemmas 8–9 (eqs. 5.30–5.36)"

    def __init__(self, r_a, r_b, dphi, T, speed, u_a, pause, start_pause, z, bound, case):
        self.r_a, self.r_b, self.dphi, self.T = r_a, r_b, dphi, T
        self.C = abs(dphi) / T
        self.speed, self.u_a, self.pause, self.start_pause = speed, u_a, pause, start_pause
        self.z, self.bound, self.case = z, bound, case

    def phase(self, t):
        """u(t): u_A + C t, held at π/2 during the pause."""
        t = np.clip(np.asarray(t, dtype=float), 0.0, self.T)
        moving = t - np.clip(t - self.start_pause, 0.0, self.pause)
        return self.u_a + self.C * moving

    def state(self, t):
        t = np.clip(np.asarray(t, dtype=float), 0.0, self.T)
        u = self.phase(t)
        sgn = math.copysign(1.0, self.dphi)
        r = (self.speed / self.C) * np.sin(u)
        r = np.where(t == 0.0, self.r_a, np.where(t == self.T, self.r_b, r))
        return r, sgn * self.C * t, sgn * u


def lemma9(r_a: float, r_b: float, dphi: float, T: float) -> Lemma9Path:
    """cos ν = 0: Lemma 9's path when |Δφ| ≤ π/2 − arcsin k_r, else the slowest path, which
    circles at r_max (module docstring; the paper's Lemma 9 says none exists)."""
    r_max = max(r_a, r_b)
    k_r, omk2 = ratios(r_a, r_b)
    bound = lemma9_bound(r_a, r_b)
    C = abs(dphi) / T
    target = abs(dphi)
    outward = r_b > r_a
    theta = -dphi if outward else dphi  # θ = −σ_r Δφ; z − ẑ = θ (eq. 5.34)
    if target <= bound:
        if target == bound:
            z = 0.5 * math.pi
        else:
            z = brentq(
                lambda z: _z_minus_zh(z, k_r, omk2) - target,
                0.0,
                0.5 * math.pi,
                xtol=1e-300,
                rtol=4 * _EPS,
            )
        speed = C * r_max / math.sin(z)
        w_a = math.asin(min(C * r_a / speed, 1.0))
        u_a = w_a if outward else math.pi - w_a
        return Lemma9Path(
            r_a, r_b, dphi, T, speed, u_a, 0.0, T, math.copysign(z, theta), bound, "cos(nu)=0"
        )
    climb = bound / C
    pause = T - climb
    if outward:
        u_a, start = math.asin(k_r), climb
    else:
        u_a, start = 0.5 * math.pi, 0.0
    return Lemma9Path(
        r_a,
        r_b,
        dphi,
        T,
        C * r_max,
        u_a,
        pause,
        start,
        -0.5 * math.pi,
        bound,
        "cos(nu)=0, circling",
    )
