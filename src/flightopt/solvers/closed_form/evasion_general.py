"""Problem B, the general case (paper §5.2, Lemmas 1–5 and Theorem 1): the path of least
risk flown at one constant speed V0, for 0 < ν < π/2, r_A ≠ r_B and C ≠ 0.

Frame. Remarks 4–5 reduce every ν to [0, π/2] (G is π-periodic in ν, and ν → −ν is the
mirror image φ → −φ); the caller does that and hands over Δφ in the reduced frame.

The path angle ψ. With w = arcsin(C r/V0) (Lemma 1) and s = ±1 the sign of the root in
eq. 5.6, put ψ = σ s w ∈ [−π/2, π/2] (σ = sign(Δρ cos ν − Δφ sin ν), eq. 3.3). Lemma 1's
dw/dτ = σ tan w ± tan ν (eq. 5.5) becomes

    dψ/dt = σ C sin(ν + ψ) / cos ψ,

and Lemma 2's integral (eq. 5.14 times σ) is

    G(ψ) − G(ψ_A) = σ C t,   G(ψ) = ψ sin ν + cos ν ln|sin(ν + ψ)|.

ψ keeps its sign (|sin ψ| = C r/V0 > 0) and so does sin(ν + ψ) (ψ = −ν is an
equilibrium: the circle r = V0 sin ν / C). So ψ at r_max is the paper's z and ψ at r_min
is ẑ = arcsin(k_r sin z) (eqs. 5.17, 5.20), and the end condition is Lemma 3's

    F(z) = (z − ẑ) sin ν + cos ν ln(sin(ν + z)/sin(ν + ẑ)) = σ σ_r C T   (eq. 5.18–5.19).

A path cannot pass through w = π/2 (r = V0/C) when cos ν ≠ 0: there ρ̇ = σ C cos ν ≠ 0
would carry r beyond V0/C. Along the path dρ/dψ = cot ψ and dφ/dψ = cot ψ cot(ν + ψ), so

    φ − φ_A = cot ν [(ρ − ρ_A) − ln(sin(ν + ψ)/sin(ν + ψ_A))] − (ψ − ψ_A)   (eq. 3.5),

and the velocity makes the angle β = π/2 − ν − ψ (+π when s = −1) with the line from the
sensor, since cos(ν + β) = σ C r/V0 (eq. 3.4).

Two forms of the end equation. F(z) = σ_r P (P = Δρ cos ν − Δφ sin ν = σ C T), divided
by sin ν, less |Δρ| cot ν, reads

    Φ(z) = (z − ẑ) + cot ν ln(k_r sin(ν + z)/sin(ν + ẑ)) = θ,   θ = −σ_r Δφ,

Lemma 10's form (θ is its φ_B, Φ(π/2) and Φ(−π/2) its boundaries φ1, φ2). Φ stays
accurate as ν → 0, where F tends to the constant |Δρ| and F's equation to an identity
(Φ tends to Lemma 7's z − ẑ + cot z − cot ẑ); F/sin ν stays accurate as C → 0, where Φ
is close to the large θ0 = cot ν ln k_r. Each residual is evaluated in both forms and
the one with the smaller terms is used. Three identities keep the terms accurate:

    z − ẑ = arcsin(−D sin z),   D = k_r cos z − cos ẑ = −(1 − k_r²)/(cos ẑ + k_r cos z),
    k_r sin(ν + z) − sin(ν + ẑ) = D sin ν,
    sin(ν + z) − sin(ν + ẑ) = 2 cos(ν + (z + ẑ)/2) sin((z − ẑ)/2).

Domain (Lemma 4) and monotonicity (Lemma 5). sin(ν + z) and sin(ν + ẑ) must share their
sign: the right part z ∈ (−ν, π/2] (both > 0), and, when k_r > sin ν, the left part
z ∈ [−π/2, z_gr), z_gr = −arcsin(sin ν / k_r) (both < 0). Φ' = −D cos z /
(sin(ν + z) sin(ν + ẑ)) > 0 on both; Φ → −∞ at the right part's end z → −ν (the path
lingers on the circle at r_max) and → +∞ at the left part's end z → z_gr (the circle at
r_min), and Φ(−π/2) > Φ(π/2) (Theorem 1). So a path exists iff θ ≤ Φ(π/2) or (k_r > sin ν
and θ ≥ Φ(−π/2)), and then it is unique.

The path coordinate q. Near the equilibrium the natural unknown is ln|ν + ψ|: for ν near
π/2 the root has cot ν ln(ν + z) ≈ −π, far below the doubles' resolution of z. So on the
right part q = ψ for ψ ≥ −ν/2 and q = −ν/2 + (ν/2) ln(2(ν + ψ)/ν) below (continuous,
with a continuous slope; q → −∞ at the equilibrium), and on the left part q = ln(−ν − ψ)
(ψ ≤ −ν there, so ψ never comes near 0). ν + ψ is carried through its logarithm even
where it underflows.

The path itself, r(t), φ(t) and the heading, is `evasion_trajectory`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

SMALL = 0.5
"""|x| below which ln(1 + x) is taken as log1p(x) of an accurately formed x."""


@dataclass(frozen=True)
class Infeasible:
    """No constant-speed path: `message` names the violated inequality with its numbers,
    `bound` the angle bound it compares with (rad; NaN in the general case)."""

    message: str
    bound: float = math.nan


def log1p_ratio(x):
    """log1p(x)/x, 1 at x = 0."""
    x = np.asarray(x, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        out = np.log1p(x) / x
    return np.where(x == 0.0, 1.0, out)


def log_abs_sin(eps, ell):
    """ln|sin ε| given ε and ℓ = ln|ε| (ε may have underflowed to 0)."""
    eps = np.asarray(eps, dtype=float)
    with np.errstate(divide="ignore"):
        direct = np.log(np.abs(np.sin(eps)))
    return np.where(np.abs(eps) < 1e-4, ell - eps * eps / 6.0, direct)


@dataclass(frozen=True)
class Frame:
    """One end-point problem in the reduced frame: 0 < ν < π/2 (`sn`, `cn` its sine and
    cosine), radii `r_a` ≠ `r_b`, unwrapped angle difference `dphi`, time `T`."""

    nu: float
    r_a: float
    r_b: float
    dphi: float
    T: float

    @property
    def sn(self) -> float:
        return math.sin(self.nu)

    @property
    def cn(self) -> float:
        return math.cos(self.nu)

    @property
    def r_max(self) -> float:
        return max(self.r_a, self.r_b)

    @property
    def k_r(self) -> float:
        return min(self.r_a, self.r_b) / self.r_max

    @property
    def one_minus_k2(self) -> float:
        """1 − k_r², without cancellation when r_A ≈ r_B."""
        d = abs(self.r_b - self.r_a) / self.r_max
        return d * (2.0 - d)

    @property
    def sigma_r(self) -> float:
        return 1.0 if self.r_b > self.r_a else -1.0

    @property
    def d_rho(self) -> float:
        """ln(r_B/r_A), accurate when r_A ≈ r_B (then ln k_r = −|Δρ| is too)."""
        return math.log1p((self.r_b - self.r_a) / self.r_a)

    @property
    def P(self) -> float:
        """Δρ cos ν − Δφ sin ν = σ C T (eq. 3.6)."""
        return self.d_rho * self.cn - self.dphi * self.sn

    @property
    def theta(self) -> float:
        """θ = −σ_r Δφ, the right side of Φ(z) = θ."""
        return -self.sigma_r * self.dphi

    @property
    def theta_rel(self) -> float:
        """θ − θ0 = σ_r P / sin ν, the right side of F(z)/sin ν = …"""
        return self.sigma_r * self.P / self.sn


def coords(f: Frame, part: int, q):
    """(ψ, ε = ν + ψ, ℓ = ln|ε|) at path coordinate q on the right (+1) or left (−1) part."""
    q = np.asarray(q, dtype=float)
    nu = f.nu
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        if part > 0:
            half = 0.5 * nu
            log_mode = q < -half
            ell_log = math.log(half) + (q + half) / half
            eps_log = np.exp(ell_log)
            psi = np.where(log_mode, eps_log - nu, q)
            eps = np.where(log_mode, eps_log, nu + q)
            ell = np.where(log_mode, ell_log, np.log(np.abs(eps)))
        else:
            eps = -np.exp(q)
            psi = eps - nu
            ell = q
    return psi, eps, ell


def _q_of(f: Frame, part: int, psi: float, eps: float) -> float:
    """The path coordinate of ψ (with ε = ν + ψ formed accurately by the caller)."""
    if part > 0:
        half = 0.5 * f.nu
        if psi >= -half:
            return float(psi)
        return -half + half * (math.log(eps) - math.log(half))
    return math.log(-eps)


def _pair(f: Frame, part: int, q):
    """The two ends of the path for the unknown q of `part` (z at r_max on the right part,
    ẑ at r_min on the left part: the end that approaches the equilibrium). Returns z, ẑ,
    z − ẑ, D, sin(ν + z), sin(ν + ẑ), their ln|·|, and ν + z, ν + ẑ."""
    k, sn = f.k_r, f.sn
    psi, eps, ell = coords(f, part, q)
    with np.errstate(divide="ignore", invalid="ignore"):
        if part > 0:
            z = psi
            sz, cz = np.sin(z), np.cos(z)
            szh = k * sz
            zh = np.arcsin(szh)
            czh = np.sqrt((1.0 - szh) * (1.0 + szh))
            D = -f.one_minus_k2 / (czh + k * cz)
            s_max = np.sin(eps)
            l_max = log_abs_sin(eps, ell)
            s_min = k * s_max - D * sn  # both terms > 0
            l_min = np.log(np.abs(s_min))
            e_max = eps
            small = (s_min < SMALL) & (f.nu + zh < 0.5 * np.pi)
            e_min = np.where(small, np.arcsin(np.minimum(s_min, 1.0)), f.nu + zh)
        else:
            zh = psi
            szh, czh = np.sin(zh), np.cos(zh)
            sz = np.clip(szh / k, -1.0, 1.0)
            z = np.arcsin(sz)
            cz = np.sqrt((1.0 - sz) * (1.0 + sz))
            D = -f.one_minus_k2 / (czh + k * cz)
            s_min = np.sin(eps)
            l_min = log_abs_sin(eps, ell)
            s_max = (s_min + D * sn) / k  # both terms < 0
            l_max = np.log(np.abs(s_max))
            e_min = eps
            e_max = np.where(s_max > -SMALL, -np.arcsin(np.minimum(-s_max, 1.0)), f.nu + z)
        dz = np.arcsin(-D * sz)
    return z, zh, dz, D, s_max, s_min, l_max, l_min, e_max, e_min


def residual(f: Frame, part: int, q):
    """Φ(z) − θ at the unknown q of `part`, in whichever form (Φ or F/sin ν, module
    docstring) has the smaller terms there. Increasing in z on both parts."""
    z, zh, dz, D, _, s_min, l_max, l_min, _, _ = _pair(f, part, q)
    cot = f.cn / f.sn
    with np.errstate(divide="ignore", invalid="ignore"):
        x = f.sn * D / s_min
        a = np.where(
            np.abs(x) <= SMALL,
            f.cn * (D / s_min) * log1p_ratio(np.where(np.abs(x) <= SMALL, x, 0.0)),
            cot * (-abs(f.d_rho) + l_max - l_min),
        )
        y = 2.0 * np.cos(f.nu + 0.5 * (z + zh)) * np.sin(0.5 * dz) / s_min
        b = cot * np.where(
            np.abs(y) <= SMALL, np.log1p(np.where(np.abs(y) <= SMALL, y, 0.0)), l_max - l_min
        )
    theta, rel = f.theta, f.theta_rel
    scale_phi = np.maximum(np.maximum(abs(theta), np.abs(a)), np.abs(dz))
    scale_f = np.maximum(np.maximum(abs(rel), np.abs(b)), np.abs(dz))
    return np.where(scale_f < scale_phi, dz + b - rel, dz + a - theta)


def F_value(f: Frame, z: float) -> float:
    """The paper's F(z) (eq. 5.19), z in the domain (for bounds in messages and tests)."""
    zh = math.asin(f.k_r * math.sin(z))
    return (z - zh) * f.sn + f.cn * math.log(math.sin(f.nu + z) / math.sin(f.nu + zh))


def boundary_values(f: Frame) -> tuple[float, float]:
    """Φ(π/2) and Φ(−π/2) (NaN when the left part is absent): Lemma 10's φ1, φ2 in this
    frame. Φ(π/2) ≥ θ0 always (the spiral, C = 0, has z = 0 on the right part)."""
    top = float(residual(f, 1, 0.5 * math.pi)) + f.theta
    if f.k_r <= f.sn:
        return top, math.nan
    q_max = math.log(math.asin(f.k_r) - f.nu)
    return top, float(residual(f, -1, q_max)) + f.theta


def _bracket(fun, q_hi: float, sign: float) -> float:
    """A q below q_hi at which sign·fun < 0 (fun → −sign·∞ as q → −∞)."""
    step = 1.0
    for _ in range(1100):
        q = q_hi - step
        if sign * fun(q) < 0 or not math.isfinite(q):
            return q
        step *= 2.0
    return -math.inf


@dataclass(frozen=True)
class Root:
    """The solution of Φ(z) = θ: its part, coordinate, z, ẑ, and the path's ends."""

    part: int
    q: float
    z: float
    zh: float
    dz: float
    q_max: float
    q_min: float
    eps_max: float
    eps_min: float

    def span(self, nu: float) -> float:
        """q_max − q_min, accurate also when the two ends are relatively close (both near
        the equilibrium when r_A ≈ r_B): ε_max − ε_min = z − ẑ, so in the logarithmic
        coordinates the span is ln(ε_max/ε_min) = log1p((z − ẑ)/ε_min)."""
        half = 0.5 * nu
        if self.part > 0:
            log_max, log_min = self.q_max < -half, self.q_min < -half
            if not (log_max or log_min):
                return self.dz  # q = ψ at both ends
            if log_max and log_min and abs(self.dz) < SMALL * abs(self.eps_max):
                return -half * math.log1p(-self.dz / self.eps_max)
        elif abs(self.dz) < SMALL * abs(self.eps_min):
            return math.log1p(self.dz / self.eps_min)
        return self.q_max - self.q_min


def solve_root(f: Frame) -> Root | Infeasible:
    """The unique root of F(z) = σ σ_r C T (Theorem 1), or why there is none."""
    top, bottom = boundary_values(f)

    def fun_right(q):
        return float(residual(f, 1, q))

    def fun_left(q):
        return float(residual(f, -1, q))

    if fun_right(0.5 * math.pi) >= 0:
        part, fun, q_hi = 1, fun_right, 0.5 * math.pi
        q_lo = _bracket(fun, q_hi, 1.0)
    elif math.isfinite(bottom) and bottom <= f.theta:
        part, fun = -1, fun_left
        q_hi = math.log(math.asin(f.k_r) - f.nu)
        q_lo = _bracket(fun, q_hi, -1.0)
    else:
        return Infeasible(_infeasible_message(f, top, bottom))
    if not math.isfinite(q_lo):
        return Infeasible(_infeasible_message(f, top, bottom))
    q = brentq(fun, q_lo, q_hi, xtol=1e-300, rtol=4 * np.finfo(float).eps, maxiter=500)
    z, zh, dz, _, _, _, _, _, e_max, e_min = (float(v) for v in _pair(f, part, q))
    if part > 0:
        q_max, q_min = q, _q_of(f, part, zh, e_min)
    else:
        q_max, q_min = _q_of(f, part, z, e_max), q
    return Root(part, q, z, zh, dz, q_max, q_min, e_max, e_min)


def _infeasible_message(f: Frame, top: float, bottom: float) -> str:
    """The violated inequality in the paper's terms (Lemmas 4–5, Theorem 1)."""
    F_top = f.sn * top + abs(f.d_rho) * f.cn
    rhs = f.sigma_r * f.P
    text = f"no constant-speed path: σ·σ_r·C·T = {rhs:.4f} > F(π/2) = {F_top:.4f}"
    if math.isfinite(bottom):
        F_bottom = f.sn * bottom + abs(f.d_rho) * f.cn
        text += f" and < F(−π/2) = {F_bottom:.4f}"
    else:
        text += f", and F has no left part (k_r = {f.k_r:.4f} ≤ sin ν = {f.sn:.4f}, Lemma 4)"
    return text + " (Lemma 5, Theorem 1)"
