"""Benchmark: the soft-landing closed forms against the seeds' fsolve baseline.

    python bench/landing.py [--n N] [--seed S] [--sub M] [--quick]

For each closed-form variant (constant mass; variable mass; constant mass with drag R·v²)
it draws N random scenarios that `solve_batch` reports admissible (code 0) and times, in
one run:

(a) `solve_batch` on the whole NumPy batch (best of several repeats);
(b) the scalar path `landing.solve(problem)`, one problem at a time, on a subsample;
(c) the seeds' method on the same subsample: `scipy.optimize.fsolve` on the two
    equations y(T) = 0, v(T) = 0 in (t*, T), from a fixed hand-picked starting guess
    t* = 0.5·√(2H/g), T = 1.5·√(2H/g) (the free-fall time from rest, scaled).

Failures are counted, not hidden:

- batch: on a second set of scenarios that are admissible *by construction* (built from
  a landing burn backwards, or forwards from a free fall with the thrust chosen to land,
  so that t* and T are known), any code ≠ 0 or |Δt*|, |ΔT| > 1e-6 s; on the drawn
  batch, any non-finite or inadmissible answer (not 0 ≤ t* < T, m(T) ≤ 0) or a residual
  of the seeds' equations above tolerance;
- scalar: status other than UNVERIFIED, or a time differing from the batch by > 1e-6 s;
- fsolve: ier ≠ 1, an inadmissible root, or a root more than 1e-6 s from the closed form.

The seeds' equations (the residuals fsolve solves):

- constant mass: seed 002 eqs. (4.6), (4.7) — seed 001 eqs. (4.16), (4.17) with the
  corrected constant c10 (MODELS.md §2 erratum);
- variable mass: seed 001 eq. (4.9) = seed 002 eq. (4.16) simplified, and seed 002
  eq. (4.17);
- drag: seed 002 eqs. (4.32), (4.33) with the free fall (4.24), (4.26) (seed 001
  eqs. (4.24), (4.25) are the case V = 0). The seeds cover only a descending start below
  the terminal speed; two extensions, marked in `_drag_free_fall`, cover a rising start
  and a start faster than terminal, so that the baseline is defined on every drawn case.

It is a benchmark, not a test: it always exits 0 and states whether the targets are met
(batch ≥ 1e6 scenarios/s, batch ≥ 100× fsolve, zero batch failures).
"""

from __future__ import annotations

import argparse
import math
import time
import warnings

import numpy as np
from scipy.optimize import fsolve

from _machine import machine
from flightopt.problems.landing import Environment, InitialState, SoftLanding, Vehicle
from flightopt.result import Status
from flightopt.solvers.closed_form import landing

VARIANTS = ("constant-mass", "variable-mass", "constant-mass-drag")
TOL_TIME = 1e-6
"""Agreement (s) required of t* and T."""
TOL_RESIDUAL = 1e-6
"""Relative residual of the seeds' equations allowed at a closed-form answer."""
TARGET_RATE = 1e6
TARGET_SPEEDUP = 100.0
GUESS = (0.5, 1.5)
"""fsolve's starting (t*, T) as multiples of the free-fall time √(2H/g)."""

# Ranges of the random scenarios.
ALTITUDE = (500.0, 20000.0)
VELOCITY = (-200.0, 50.0)
MASS = (1.0, 2000.0)  # drawn log-uniformly
EXHAUST = (500.0, 4000.0)
THRUST_TO_WEIGHT = (1.2, 5.0)  # α k / (m0 g)
GRAVITY = (1.6, 9.81)
DRAG_PER_MASS = (1e-6, 1e-4)  # R / m0 (1/m), drawn log-uniformly
MAX_BURN_FRACTION = 0.95
"""Constructed cases burn at most this fraction of m0 (dry mass is 0)."""


# --------------------------------------------------------------------------- scenarios


def _loguniform(rng, bounds, n):
    return np.exp(rng.uniform(np.log(bounds[0]), np.log(bounds[1]), n))


def _within(x, bounds):
    return (bounds[0] <= x) & (x <= bounds[1])


def _common(rng, n):
    """g, m0, k drawn in their ranges."""
    return rng.uniform(*GRAVITY, n), _loguniform(rng, MASS, n), rng.uniform(*EXHAUST, n)


def draw(rng, n, variant):
    """n scenarios drawn independently in the ranges (not all admissible)."""
    g, m0, k = _common(rng, n)
    tw = rng.uniform(*THRUST_TO_WEIGHT, n)
    drag = variant == "constant-mass-drag"
    return {
        "H": rng.uniform(*ALTITUDE, n),
        "V": rng.uniform(*VELOCITY, n),
        "m0": m0,
        "k": k,
        "alpha": tw * m0 * g / k,
        "g": g,
        "R": m0 * _loguniform(rng, DRAG_PER_MASS, n) if drag else np.zeros(n),
    }


def run_batch(variant, s):
    return landing.solve_batch(
        altitude=s["H"],
        velocity=s["V"],
        mass=s["m0"],
        exhaust_velocity=s["k"],
        max_mass_flow=s["alpha"],
        gravity=s["g"],
        drag_coefficient=s["R"],
        constant_mass=variant != "variable-mass",
    )


def _take(s, mask):
    return {name: value[mask] for name, value in s.items()}


def _concat(parts, n):
    return {name: np.concatenate([p[name] for p in parts])[:n] for name in parts[0]}


def admissible_draws(rng, n, variant):
    """n drawn scenarios that `solve_batch` reports admissible, and the code counts of
    all the draws made to find them."""
    parts, kept, counts = [], 0, {}
    while kept < n:
        s = draw(rng, n, variant)
        code = run_batch(variant, s)["code"]
        for c, count in zip(*np.unique(code, return_counts=True), strict=True):
            counts[int(c)] = counts.get(int(c), 0) + int(count)
        parts.append(_take(s, code == 0))
        kept += int(np.sum(code == 0))
    return _concat(parts, n), counts


def _backward_free_fall(rng, y_s, v_s, g):
    """Initial states from which a vacuum free fall reaches (y*, v*) at t* ≥ 0, with
    V in its range; returns H, V, t*."""
    lo = np.maximum(0.0, (VELOCITY[0] - v_s) / g)
    t_s = rng.uniform(lo, (VELOCITY[1] - v_s) / g)
    return y_s - v_s * t_s - 0.5 * g * t_s * t_s, v_s + g * t_s, t_s


def _constructed_vacuum(rng, n, variant):
    """Built backwards: a full burn that ends at rest on the ground fixes the switch
    state; a free fall before it fixes the initial state."""
    g, m0, k = _common(rng, n)
    a_t = rng.uniform(*THRUST_TO_WEIGHT, n) * g
    brake = a_t - g
    alpha = a_t * m0 / k
    # Burn fraction that a constant-mass burn from a random altitude below 20 km needs.
    burn0 = np.sqrt(2.0 * rng.uniform(0.0, ALTITUDE[1], n) / brake)
    f = alpha * burn0 / m0
    if variant == "constant-mass":
        burn = burn0
        v_s, y_s = -brake * burn, 0.5 * brake * burn * burn
    else:
        f = np.minimum(f, MAX_BURN_FRACTION)
        burn = f * m0 / alpha
        L = -np.log1p(-f)
        m_f = 1.0 - f
        v_s = g * burn - k * L  # seed 001 (4.6) at v(T) = 0
        # altitude lost in the burn: ∫ v dt, with ∫ ln(m0/m) dt = (m0/α)(u ln u − u + 1)
        drop = v_s * burn + k * (m0 / alpha) * (m_f * np.log(m_f) - m_f + 1.0) - 0.5 * g * burn**2
        y_s = -drop
    H, V, t_s = _backward_free_fall(rng, y_s, v_s, g)
    ok = (alpha * burn0 / m0 < MAX_BURN_FRACTION) & _within(H, ALTITUDE)
    s = {"H": H, "V": V, "m0": m0, "k": k, "alpha": alpha, "g": g, "R": np.zeros(n)}
    s |= {"t_s": t_s, "t_f": t_s + burn}
    return _take(s, ok)


def _drag_descent(H, s0, S, g):
    """Descending drag-limited free fall from speed s0 ≥ 0 at altitude H (seed 002
    eqs. 4.24, 4.26, in speed s = −v; coth in place of tanh above the terminal speed).
    Returns the time to reach the ground and a function t ↦ (altitude, speed)."""
    vt, r = np.sqrt(g / S), np.sqrt(S * g)
    below = s0 < vt
    with np.errstate(divide="ignore", invalid="ignore"):
        a = np.where(below, np.atanh(s0 / vt), np.atanh(vt / s0))
        grow = np.exp(S * H)
        t_ground = (
            np.where(below, np.acosh(np.cosh(a) * grow) - a, np.asinh(np.sinh(a) * grow) - a) / r
        )

    def state(t):
        with np.errstate(divide="ignore", invalid="ignore"):
            x = a + r * t
            speed = np.where(below, vt * np.tanh(x), vt / np.tanh(x))
            drop = np.where(below, np.log(np.cosh(x) / np.cosh(a)), np.log(np.sinh(x) / np.sinh(a)))
        return H - drop / S, speed

    return t_ground, state


def _constructed_drag(rng, n):
    """Built forwards: a free fall (to the apex first if rising) for a random fraction of
    the time to the ground, then the thrust whose burn lands exactly from there."""
    g, m0, k = _common(rng, n)
    S = _loguniform(rng, DRAG_PER_MASS, n)
    H, V = rng.uniform(*ALTITUDE, n), rng.uniform(*VELOCITY, n)
    vt, r = np.sqrt(g / S), np.sqrt(S * g)
    rising = V > 0
    t_apex = np.where(rising, np.arctan(V / vt) / r, 0.0)
    H0 = np.where(rising, H + np.log1p(S * V * V / g) / (2 * S), H)
    t_ground, state = _drag_descent(H0, np.where(rising, 0.0, -V), S, g)
    t_fall = rng.uniform(0.0, 1.0, n) * t_ground
    y_s, s_s = state(t_fall)
    with np.errstate(divide="ignore", invalid="ignore"):
        # burn (tan law, seed 002 eq. 4.29) from speed s* losing y*: 1 + S s*²/P = e^{2Sy*}
        brake = S * s_s * s_s / np.expm1(2 * S * y_s)
        burn = np.arctan(s_s * np.sqrt(S / brake)) / np.sqrt(S * brake)
    a_t = g + brake
    alpha = a_t * m0 / k
    tw = a_t / g
    ok = _within(tw, THRUST_TO_WEIGHT) & (y_s > 0)
    ok &= alpha * burn / m0 < MAX_BURN_FRACTION
    t_s = t_apex + t_fall
    s = {"H": H, "V": V, "m0": m0, "k": k, "alpha": alpha, "g": g, "R": S * m0}
    s |= {"t_s": t_s, "t_f": t_s + burn}
    return _take(s, ok)


def constructed(rng, n, variant):
    """n scenarios admissible by construction, with their exact t* and T."""
    parts, kept = [], 0
    while kept < n:
        if variant == "constant-mass-drag":
            part = _constructed_drag(rng, n)
        else:
            part = _constructed_vacuum(rng, n, variant)
        parts.append(part)
        kept += part["H"].size
    return _concat(parts, n)


# --------------------------------------------------------------------- seeds' equations

_NAN2 = (math.nan, math.nan)


def res_constant(x, H, V, g, a_t):
    """Seed 002 eqs. (4.6) v(T) = 0 and (4.7) y(T) = 0; A K = αk/m0 = a_t."""
    t0, tk = x
    v = V - a_t * t0 + a_t * tk - g * tk
    y = H + 0.5 * a_t * t0 * t0 + V * tk - a_t * t0 * tk + 0.5 * a_t * tk * tk - 0.5 * g * tk * tk
    return v, y


def res_variable(x, H, V, g, m0, k, alpha):
    """Seed 001 eq. (4.9) v(T) = 0 and seed 002 eq. (4.17) y(T) = 0 (u = k, K = α)."""
    t0, tk = x
    m = alpha * t0 - alpha * tk + m0
    try:
        ln_m = math.log(abs(m))
    except ValueError:
        return _NAN2
    ln_m0 = math.log(m0)
    c = k * t0 - k * tk + k * m0 / alpha
    v = -k * ln_m - g * tk + V + k * ln_m0
    y = H - ln_m0 * c + V * tk + ln_m * c + k * tk - k * t0 - 0.5 * g * tk * tk
    return v, y


def _drag_free_fall(t, H, V, g, S):
    """Velocity and altitude at time t of the free fall with drag S·v² (S = R/m0)."""
    vt, r = math.sqrt(g / S), math.sqrt(S * g)
    if V > 0:
        # Extension (not in the seeds): rising, drag and gravity both pull down,
        # v = vt·tan(r(t_a − t)) up to the apex at t_a; then the seeds' fall from rest.
        t_a = math.atan(V / vt) / r
        if t <= t_a:
            return vt * math.tan(r * (t_a - t)), H + math.log(
                math.cos(r * (t_a - t)) / math.cos(r * t_a)
            ) / S
        H, V, t = H - math.log(math.cos(r * t_a)) / S, 0.0, t - t_a
    speed = -V
    if speed < vt:
        W = math.atanh(V / vt) / r  # seed 002: W = atanh(√(S/g) V)/√(Sg)
        v = vt * math.tanh(W * r - t * r)  # (4.24)
        y = -math.log(abs(math.cosh(r * (t - W)))) / S + H + math.log(abs(math.cosh(W * r))) / S
        return v, y  # (4.26)
    # Extension (not in the seeds): faster than terminal, v = vt·coth(r(W − t)).
    W = math.atanh(vt / V) / r
    return vt / math.tanh(r * (W - t)), H - math.log(math.sinh(r * (W - t)) / math.sinh(r * W)) / S


def res_drag(x, H, V, g, a_t, S):
    """Seed 002 eqs. (4.32) v(T) = 0 and (4.33) y(T) = 0 (P = Ku/m0 − g, S = γ/m0)."""
    t0, tk = x
    P = a_t - g
    try:
        v0, y0 = _drag_free_fall(t0, H, V, g, S)
        beta = math.atan(v0 * math.sqrt(S / P))  # atan(√(g/P)·tanh(√(Sg)(W − t0)))
        phase = beta + math.sqrt(S * P) * (tk - t0)
        v = math.sqrt(P / S) * math.tan(phase)
        y = -math.log(math.cos(phase)) / S + math.log(math.cos(beta)) / S + y0
    except (ValueError, OverflowError, ZeroDivisionError):
        return _NAN2
    return v, y


def seed_system(variant, s, i):
    """The residual function and its extra arguments for scenario i."""
    H, V, g, m0, k, alpha = (float(s[name][i]) for name in ("H", "V", "g", "m0", "k", "alpha"))
    a_t = alpha * k / m0
    if variant == "constant-mass":
        return res_constant, (H, V, g, a_t)
    if variant == "variable-mass":
        return res_variable, (H, V, g, m0, k, alpha)
    return res_drag, (H, V, g, a_t, float(s["R"][i]) / m0)


def residual_failures(variant, s, out):
    """Scenarios whose closed-form (t*, T) leaves a seeds' residual above tolerance
    (relative to |V| + √(2gH) for v, H for y); and the worst relative residual."""
    bad, worst = 0, 0.0
    for i in range(s["H"].size):
        func, args = seed_system(variant, s, i)
        v, y = func((float(out["switch_time"][i]), float(out["final_time"][i])), *args)
        H, V, g = args[0], args[1], args[2]
        rel = max(abs(v) / (abs(V) + math.sqrt(2 * g * H)), abs(y) / H)
        if not rel <= TOL_RESIDUAL:  # also NaN
            bad += 1
            rel = math.inf if math.isnan(rel) else rel
        worst = max(worst, rel)
    return bad, worst


# ------------------------------------------------------------------------------ timing


def best_rate(fn, n, repeats):
    best = math.inf
    for _ in range(repeats):
        start = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - start)
    return n / best


def inadmissible(t_s, t_f, m0, alpha):
    """0 ≤ t* < T and m0 − α(T − t*) > 0 (dry mass 0) fail, or a value is not finite."""
    with np.errstate(invalid="ignore"):
        ok = np.isfinite(t_s) & np.isfinite(t_f) & (t_s >= 0) & (t_s < t_f)
        ok &= m0 - alpha * (t_f - t_s) > 0
    return ~ok


def bench_batch(variant, s, repeats):
    out = run_batch(variant, s)
    rate = best_rate(lambda: run_batch(variant, s), s["H"].size, repeats)
    bad = inadmissible(out["switch_time"], out["final_time"], s["m0"], s["alpha"])
    bad |= out["code"] != 0
    return rate, out, int(bad.sum())


def check_constructed(variant, c):
    out = run_batch(variant, c)
    with np.errstate(invalid="ignore"):
        err = np.maximum(
            np.abs(out["switch_time"] - c["t_s"]), np.abs(out["final_time"] - c["t_f"])
        )
    bad = (out["code"] != 0) | ~(err <= TOL_TIME)
    return int(bad.sum()), float(np.nanmax(err))


def problems(variant, s, idx):
    constant = variant != "variable-mass"
    return [
        SoftLanding(
            Vehicle(float(s["m0"][i]), float(s["k"][i]), float(s["alpha"][i]), 0.0, constant),
            InitialState(float(s["H"][i]), float(s["V"][i])),
            Environment(gravity=float(s["g"][i]), drag_coefficient=float(s["R"][i])),
        )
        for i in idx
    ]


def bench_scalar(variant, s, out, idx):
    todo = problems(variant, s, idx)
    start = time.perf_counter()
    results = [landing.solve(p) for p in todo]
    rate = len(todo) / (time.perf_counter() - start)
    bad = 0
    for i, res in zip(idx, results, strict=True):
        ok = res.status is Status.UNVERIFIED
        ok = ok and abs(res["switch_time"] - out["switch_time"][i]) <= TOL_TIME
        ok = ok and abs(res["final_time"] - out["final_time"][i]) <= TOL_TIME
        bad += not ok
    return rate, bad


def bench_fsolve(variant, s, out, idx):
    systems = [seed_system(variant, s, i) for i in idx]
    guesses = [(GUESS[0] * t, GUESS[1] * t) for t in np.sqrt(2 * s["H"][idx] / s["g"][idx])]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # fsolve's "not making progress"
        start = time.perf_counter()
        roots = [
            fsolve(func, x0, args=args, full_output=True)
            for (func, args), x0 in zip(systems, guesses, strict=True)
        ]
        rate = len(idx) / (time.perf_counter() - start)
    x = np.array([root[0] for root in roots])
    failed = np.array([root[2] for root in roots]) != 1
    spurious = ~failed & inadmissible(x[:, 0], x[:, 1], s["m0"][idx], s["alpha"][idx])
    with np.errstate(invalid="ignore"):
        off = ~(np.abs(x[:, 0] - out["switch_time"][idx]) <= TOL_TIME)
        off |= ~(np.abs(x[:, 1] - out["final_time"][idx]) <= TOL_TIME)
    off &= ~failed & ~spurious
    kinds = {"ier≠1": failed, "inadmissible root": spurious, "admissible but off": off}
    return rate, kinds


def outside_seed_domain(s, idx):
    """Drag cases the seeds' formulas do not cover (rising start, faster than terminal)."""
    vt = np.sqrt(s["g"][idx] * s["m0"][idx] / s["R"][idx])
    return (s["V"][idx] > 0) | (-s["V"][idx] >= vt)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--n", type=int, default=100_000, help="batch size (default 100000)")
    parser.add_argument("--seed", type=int, default=20240601, help="RNG seed")
    parser.add_argument("--sub", type=int, default=2000, help="subsample for scalar and fsolve")
    parser.add_argument("--repeats", type=int, default=5, help="batch timing repeats")
    parser.add_argument("--quick", action="store_true", help="smoke run: N = 2000, sub = 200")
    args = parser.parse_args(argv)
    if args.quick:
        args.n, args.sub, args.repeats = 2000, 200, 3
    args.sub = min(args.sub, args.n)

    print(f"soft-landing benchmark: N = {args.n}, subsample = {args.sub}, seed = {args.seed}")
    print(f"machine: {machine()}")
    print(f"fsolve start: t* = {GUESS[0]}·√(2H/g), T = {GUESS[1]}·√(2H/g); tol {TOL_TIME:g} s")
    rows, notes, met = [], [], True
    for number, variant in enumerate(VARIANTS):
        rng = np.random.default_rng([args.seed, number])
        s, counts = admissible_draws(rng, args.n, variant)
        c = constructed(rng, args.n, variant)
        rate_b, out, bad_drawn = bench_batch(variant, s, args.repeats)
        bad_res, worst = residual_failures(variant, s, out)
        bad_made, err_made = check_constructed(variant, c)
        bad_b = bad_drawn + bad_res + bad_made
        idx = np.arange(args.sub)
        rate_s, bad_s = bench_scalar(variant, s, out, idx)
        rate_f, fsolve_kinds = bench_fsolve(variant, s, out, idx)
        failed_f = np.logical_or.reduce(list(fsolve_kinds.values()))
        bad_f = int(failed_f.sum())
        rows += [
            (variant, "solve_batch", args.n, rate_b, rate_b / rate_f, bad_b),
            (variant, "solve (scalar)", args.sub, rate_s, rate_s / rate_f, bad_s),
            (variant, "fsolve (seeds)", args.sub, rate_f, 1.0, bad_f),
        ]
        drawn = sum(counts.values())
        rejected = ", ".join(f"code {k}: {v}" for k, v in sorted(counts.items()) if k)
        note = (
            f"{variant}: {drawn} draws, {counts.get(0, 0)} admissible (rejected "
            f"{rejected or 'none'}), first {args.n} kept. Batch failures: {bad_drawn} "
            f"inadmissible answers, {bad_res} seeds' residual > {TOL_RESIDUAL:g} (worst "
            f"{worst:.1e}), {bad_made} of {c['H'].size} admissible by construction (max "
            f"|Δt*|, |ΔT| {err_made:.1e} s). fsolve failures: "
            + ", ".join(f"{int(v.sum())} {k}" for k, v in fsolve_kinds.items())
        )
        if variant == "constant-mass-drag":
            outside = outside_seed_domain(s, idx)
            note += (
                f"; fsolve failed on {int(failed_f[~outside].sum())} of the {int((~outside).sum())}"
                f" cases in the seeds' domain (descending, below terminal speed) and on "
                f"{int(failed_f[outside].sum())} of the {int(outside.sum())} that need the "
                "extensions (rising, or faster than terminal)"
            )
        notes.append(note + ".")
        met &= rate_b >= TARGET_RATE and rate_b >= TARGET_SPEEDUP * rate_f and bad_b == 0

    columns = ("variant", "method", "n", "scenarios/s", "× fsolve", "failures")
    header = "{:<20} {:<16} {:>7} {:>13} {:>10} {:>9}".format(*columns)
    print()
    print(header)
    print("-" * len(header))
    for variant, method, n, rate, ratio, bad in rows:
        print(f"{variant:<20} {method:<16} {n:>7} {rate:>13.4g} {ratio:>10.1f} {bad:>9}")
    print()
    for note in notes:
        print(f"- {note}")
    print()
    verdict = "MET" if met else "NOT MET"
    print(
        f"targets (batch ≥ {TARGET_RATE:.0e} scenarios/s, ≥ {TARGET_SPEEDUP:g}× fsolve, "
        f"0 batch failures on admissible inputs, every variant): {verdict}"
        + (" [--quick: sizes too small for representative rates]" if args.quick else "")
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
