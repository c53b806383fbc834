"""Where a constant-speed path of least risk exists (paper §5.5: Lemma 10, Figs. 13–15),
for whole grids of end points at once.

Normalised coordinates (Remark 3): A at polar angle 0 and distance 1 from the sensor; B at
distance `ratio` = r_B/r_A and unwrapped polar angle `dphi` = φ_B − φ_A (the winding is the
caller's). With k_r = min(ratio, 1/ratio) and θ = −σ_r Δφ (Remark 6: B outside the circle
r_A is B inside it with φ mirrored), `evasion_general` shows that a path exists iff

    θ ≤ φ1(k_r)   or   (k_r > sin ν and θ ≥ φ2(k_r)),

    φ1 = π/2 − arcsin k_r + ctg ν · ln(k_r cos ν / sin(ν + arcsin k_r)) = Φ(π/2),
    φ2 = −π/2 + arcsin k_r + ctg ν · ln(k_r cos ν / sin(arcsin k_r − ν)) = Φ(−π/2),

the paper's boundary curves (its φ1, φ2 include φ0 = ln k_r ctg ν, eq. 5.41, in the ln).
Lemma 10 states this for the working region φ0 − π ≤ φ_B ≤ φ0 + π (its first
inequalities), which `working_angle` picks. Both logarithms are evaluated as
log1p(x)·ctg ν with x formed without cancellation, so that ν → 0 gives Lemma 7's
|Δφ| ≥ ctg(arcsin k_r) + arcsin k_r − π/2 in the limit (and sin ν = 0 exactly is that).

Special cases: ratio = 1 (the circle) and C = 0 (the spiral, θ = φ0 ≤ φ1) always have a
path. cos ν = 0: every end point has one (`evasion_special`: the path may circle on
r = V0/C); ``strict_lemma9=True`` gives the paper's Lemma 9 region |Δφ| ≤ π/2 − arcsin k_r
instead (Fig. 15, where the region is the disc on the diameter from the sensor to A and
the half-plane x ≥ r_A beyond it).
"""

from __future__ import annotations

import math

import numpy as np

from .evasion_speed import SPECIAL_ANGLE, reduce_nu

SMALL = 0.5


def _log_term(sn, cn, D, s_min):
    """ctg ν · ln(1 + x), x = sin ν·D/s_min, as cos ν·(D/s_min)·log1p(x)/x near x = 0."""
    with np.errstate(divide="ignore", invalid="ignore"):
        x = sn * D / s_min
        small = np.abs(x) <= SMALL
        xs = np.where(small, x, 1.0)
        near = cn * (D / s_min) * np.where(xs == 0.0, 1.0, np.log1p(xs) / xs)
        far = np.divide(cn, sn) * np.log(np.abs(1.0 + x))
    return np.where(small, near, far)


def boundaries(nu: float, k_r):
    """φ0, φ1, φ2 (rad) for 0 < k_r < 1 in the reduced frame ν ∈ [0, π/2] (Remarks 4–5;
    a ν that reduces to a negative one mirrors the curves: φ → −φ). φ2 is NaN where
    k_r ≤ sin ν (no left part). At cos ν = 0: φ0 = 0, φ1 = −φ2 = π/2 − arcsin k_r
    (Lemma 9's bounds). Returns a dict of arrays shaped like k_r."""
    nu_c, _ = reduce_nu(nu)
    k = np.asarray(k_r, dtype=float)
    sn, cn = np.float64(math.sin(nu_c)), np.float64(math.cos(nu_c))
    if sn < SPECIAL_ANGLE:
        sn, cn = np.float64(0.0), np.float64(1.0)
    root = np.sqrt((1.0 - k) * (1.0 + k))  # cos(arcsin k_r)
    half = 0.5 * np.pi - np.arcsin(k)
    if cn < SPECIAL_ANGLE:
        return {"phi0": np.zeros(k.shape), "phi1": half, "phi2": -half}
    with np.errstate(divide="ignore", invalid="ignore"):
        phi0 = (cn / sn) * np.log(k) if sn > 0 else np.full(k.shape, -np.inf)
    # At z = ±π/2: D = −cos(arcsin k_r), sin(ν ± arcsin k_r) = sin ν·root ± cos ν·k_r.
    top = half + _log_term(sn, cn, -root, sn * root + cn * k)
    s_bottom = sn * root - cn * k  # sin(ν − arcsin k_r) < 0 on the left part
    bottom = -half + _log_term(sn, cn, -root, s_bottom)
    bottom = np.where(k > sn, bottom, np.nan)
    return {"phi0": phi0, "phi1": top, "phi2": bottom}


def exists(nu: float, ratio, dphi, *, strict_lemma9: bool = False):
    """True where a constant-speed path of least risk joins A to B (boolean array
    broadcasting `ratio` = r_B/r_A and `dphi` = φ_B − φ_A, unwrapped; False where B is at
    the sensor, ratio = 0, or either is not finite)."""
    nu_c, mirror = reduce_nu(nu)
    ratio, dphi = np.broadcast_arrays(
        np.asarray(ratio, dtype=float), mirror * np.asarray(dphi, dtype=float)
    )
    valid = (ratio > 0) & np.isfinite(ratio) & np.isfinite(dphi)
    ratio = np.where(valid, ratio, 0.5)
    inside = ratio < 1.0
    with np.errstate(divide="ignore"):
        k = np.where(inside, ratio, 1.0 / ratio)
    theta = np.where(inside, dphi, -dphi)
    circle = ratio == 1.0
    kk = np.where(circle, 0.5, k)  # placeholder where the circle answers
    if math.cos(nu_c) < SPECIAL_ANGLE:
        if not strict_lemma9:
            return valid & ~(circle & (dphi == 0.0))
        ok = np.abs(theta) <= 0.5 * np.pi - np.arcsin(kk)
    else:
        b = boundaries(nu_c, kk)
        ok = (theta <= b["phi1"]) | (theta >= b["phi2"])  # NaN φ2 compares False
    return valid & np.where(circle, dphi != 0.0, ok)


def working_angle(nu: float, ratio, dphi):
    """dphi moved by 2πk into the working region [φ0 − π, φ0 + π), φ0 = ln(ratio)·ctg ν
    (paper Fig. 7; about 0 when sin ν = 0): the winding of least risk."""
    nu_c, mirror = reduce_nu(nu)
    sn = math.sin(nu_c)
    with np.errstate(divide="ignore"):
        center = (
            mirror * np.log(np.asarray(ratio, dtype=float)) * math.cos(nu_c) / sn
            if sn >= SPECIAL_ANGLE
            else np.zeros(np.shape(ratio))
        )
    d = np.asarray(dphi, dtype=float)
    return d - 2.0 * np.pi * np.floor((d - center + np.pi) / (2.0 * np.pi))
