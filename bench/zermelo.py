"""Benchmark: the closed-form Zermelo minimum time in the linear shear current against a
hand-written CasADi/IPOPT direct transcription.

    python bench/zermelo.py [--n N] [--sub M] [--seed S] [--quick]

Problem (MODELS.md §4, seed 000): V = 1, rate = 1 (h = 1), u = −y, v = 0, target at the
origin, N random start points (fixed seed) in x ∈ [−4, 4], y ∈ [−3, 3] (current up to 3V).
Every target is reachable when V > 0 (`zermelo_shear` module docstring), and with the
target at the origin the extremal is unique, so the NLP has one answer to find.

(a) closed form: `zermelo_shear.minimum_time` on the whole batch (best of several
    repeats). Checked independently: the heading law tan β = tan β_s + rate·t from the
    found β_s is flown for the found T by `solve_ivp` (DOP853, rtol = atol = 1e-13) for
    all N points at once (time scaled to [0, 1] per point); failures are a non-finite or
    unreachable answer, or a miss distance > 1e-10 h.
(b) baseline: casadi.Opti, RK4 on 200 intervals, free final time, heading per interval,
    minimise T, built once with the start as a parameter and solved once per point of a
    subsample of M points, from the straight line start → target (heading and states)
    with T0 = distance/V. Failures: IPOPT's status not Solve_Succeeded, or
    |T − T_closed form| > 1e-6. IPOPT's own tolerance is 1e-10, so |ΔT| is the
    transcription's error: with the heading constant on each interval it is O(Δt²)
    (one start: 9.5e-6, 2.4e-6, 6.0e-7 s at 100, 200, 400 intervals), and from the
    straight-line guess some solves end in Infeasible_Problem_Detected.

(c) indirect shooting (`flightopt.solvers.shooting.zermelo.solve`, the whole solve with
    its fan of extremals, best of 10 repeats, 3 with --quick) on the two published
    cases: PROPT zermeloOne (w = exp(−x² − y² + 0.25)) and Betts Ex. 10.148 (the linear
    shear, flown numerically here); target ≤ 50 ms a solve each.

It is a benchmark, not a test: it always exits 0 and states whether the targets are met
(closed form ≥ 1000× the solves/s of IPOPT, ODE miss ≤ 1e-10, 100 % closed-form success).
"""

from __future__ import annotations

import argparse
import math
import time

import casadi
import numpy as np
from scipy.integrate import solve_ivp

from _machine import machine
from flightopt.solvers.closed_form import zermelo_shear as zs

AIRSPEED, RATE = 1.0, 1.0
BOX_X, BOX_Y = (-4.0, 4.0), (-3.0, 3.0)
INTERVALS = 200
TOL_TIME = 1e-6
"""IPOPT's T must match the closed form to this (s)."""
TOL_MISS = 1e-10
"""Closed form: largest miss distance of the re-simulated heading law (units of h)."""
TARGET_SPEEDUP = 1000.0


def starts(rng, n):
    """n start points in the box, none closer than 1e-3 to the target (no T ≈ 0)."""
    out = np.empty((0, 2))
    while len(out) < n:
        p = np.column_stack([rng.uniform(*BOX_X, n), rng.uniform(*BOX_Y, n)])
        out = np.vstack([out, p[np.hypot(*p.T) > 1e-3]])
    return out[:n, 0], out[:n, 1]


def best_time(fn, repeats):
    best = math.inf
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best


def ode_miss(xs, ys, heading, T):
    """Fly every point's heading law at once; time scaled to s ∈ [0, 1] (t = s·T_i)."""
    beta = zs.heading_law(heading, RATE)
    n = len(xs)

    def rhs(s, p):
        b = beta(s * T)
        y = p[n:]
        return np.concatenate([T * (AIRSPEED * np.cos(b) - RATE * y), T * AIRSPEED * np.sin(b)])

    sol = solve_ivp(
        rhs, (0.0, 1.0), np.concatenate([xs, ys]), method="DOP853", rtol=1e-13, atol=1e-13
    )
    x, y = sol.y[:n, -1], sol.y[n:, -1]
    return np.hypot(x, y) / (AIRSPEED / RATE), sol.success


def build_opti():
    """Direct transcription: RK4, INTERVALS steps of T/INTERVALS, free T, min T."""
    opti = casadi.Opti()
    X = opti.variable(2, INTERVALS + 1)
    beta = opti.variable(1, INTERVALS)
    T = opti.variable()
    start = opti.parameter(2)
    dt = T / INTERVALS

    def f(p, b):
        return casadi.vertcat(AIRSPEED * casadi.cos(b) - RATE * p[1], AIRSPEED * casadi.sin(b))

    for k in range(INTERVALS):
        p, b = X[:, k], beta[k]
        k1 = f(p, b)
        k2 = f(p + 0.5 * dt * k1, b)
        k3 = f(p + 0.5 * dt * k2, b)
        k4 = f(p + dt * k3, b)
        opti.subject_to(X[:, k + 1] == p + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4))
    opti.subject_to(X[:, 0] == start)
    opti.subject_to(X[:, INTERVALS] == 0)
    opti.subject_to(T >= 1e-6)
    opti.minimize(T)
    opti.solver(
        "ipopt",
        {"print_time": False},
        {"print_level": 0, "sb": "yes", "tol": 1e-10},
    )
    return opti, X, beta, T, start


def solve_ipopt(problem, x0, y0):
    opti, X, beta, T, start = problem
    distance = math.hypot(x0, y0)
    s = np.linspace(0.0, 1.0, INTERVALS + 1)
    opti.set_value(start, [x0, y0])
    opti.set_initial(X, np.vstack([x0 * (1 - s), y0 * (1 - s)]))
    opti.set_initial(beta, math.atan2(-y0, -x0) * np.ones(INTERVALS))
    opti.set_initial(T, distance / AIRSPEED)
    try:
        value = opti.solve().value(T)
    except RuntimeError:  # IPOPT did not succeed; CasADi raises whatever the options
        value = opti.debug.value(T)
    return float(value), opti.stats()["return_status"]


TARGET_SHOOTING_MS = 50.0


def _shooting_ms(case_id: str, repeats: int) -> tuple[float, float]:
    """Best wall time (ms) of the whole indirect-shooting solve of a published case,
    and the final time it finds."""
    from flightopt.problems.zermelo_cases import CASES
    from flightopt.solvers.shooting import zermelo as shooting

    problem = next(c.problem for c in CASES if c.id == case_id)
    best = math.inf
    for _ in range(repeats):
        start = time.perf_counter()
        result = shooting.solve(problem)
        best = min(best, time.perf_counter() - start)
    return best * 1e3, result.quantities["final_time"]


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--n", type=int, default=1000, help="closed-form batch (default 1000)")
    parser.add_argument("--sub", type=int, default=50, help="IPOPT subsample (default 50)")
    parser.add_argument("--seed", type=int, default=20240601, help="RNG seed")
    parser.add_argument("--repeats", type=int, default=7, help="closed-form timing repeats")
    parser.add_argument("--quick", action="store_true", help="IPOPT on 10 points only")
    args = parser.parse_args(argv)
    if args.quick:
        args.sub = 10
    args.sub = min(args.sub, args.n)

    rng = np.random.default_rng(args.seed)
    xs, ys = starts(rng, args.n)
    print(
        f"Zermelo benchmark (linear shear u = −y, V = 1, h = 1, target origin): "
        f"N = {args.n} starts in x ∈ {list(BOX_X)}, y ∈ {list(BOX_Y)}, "
        f"IPOPT subsample = {args.sub}, seed = {args.seed}"
    )
    print(f"machine: {machine(CasADi=casadi.__version__)}")

    def closed():
        return zs.minimum_time(xs, ys, 0.0, 0.0, AIRSPEED, RATE)

    out = closed()
    t_closed = best_time(closed, args.repeats)
    T, heading = out["final_time"], out["initial_heading"]
    miss, ode_ok = ode_miss(xs, ys, heading, T)
    bad_closed = ~out["reachable"] | ~np.isfinite(T) | ~(miss <= TOL_MISS) | (not ode_ok)
    several = int(np.sum(out["n_extremals"] > 1))

    problem = build_opti()
    idx = np.arange(args.sub)
    solve_ipopt(problem, float(xs[0]), float(ys[0]))  # warm-up: CasADi builds the solver
    t0 = time.perf_counter()
    answers = [solve_ipopt(problem, float(xs[i]), float(ys[i])) for i in idx]
    t_ipopt = time.perf_counter() - t0
    T_ipopt = np.array([a[0] for a in answers])
    not_succeeded = np.array([a[1] != "Solve_Succeeded" for a in answers])
    dT = np.abs(T_ipopt - T[idx])
    off = ~not_succeeded & ~(dT <= TOL_TIME)
    bad_ipopt = int(not_succeeded.sum() + off.sum())
    ok = ~not_succeeded

    rate_closed = args.n / t_closed
    rate_ipopt = args.sub / t_ipopt
    ratio = rate_closed / rate_ipopt
    rows = [
        (
            "closed form (batch)",
            args.n,
            rate_closed,
            ratio,
            f"{np.max(miss):.1e} (ODE miss)",
            int(bad_closed.sum()),
        ),
        (
            "CasADi/IPOPT RK4-200",
            args.sub,
            rate_ipopt,
            1.0,
            f"{np.max(dT[ok]) if ok.any() else math.nan:.1e} (max |ΔT|)",
            bad_ipopt,
        ),
    ]
    columns = ("method", "n", "solves/s", "× IPOPT", "accuracy", "failures")
    header = "{:<22} {:>6} {:>12} {:>10} {:>22} {:>9}".format(*columns)
    print()
    print(header)
    print("-" * len(header))
    for name, n, rate, r, acc, bad in rows:
        print(f"{name:<22} {n:>6} {rate:>12.4g} {r:>10.1f} {acc:>22} {bad:>9}")
    print()
    print(
        f"- closed form: {int(out['reachable'].sum())}/{args.n} reachable, {several} with "
        f"several extremals, T in [{np.min(T):.3f}, {np.max(T):.3f}] s; ODE re-simulation "
        f"(DOP853, rtol 1e-13) max miss {np.max(miss):.2e} h, median {np.median(miss):.1e} h."
    )
    print(
        f"- IPOPT: {int(not_succeeded.sum())} not Solve_Succeeded "
        f"({', '.join(sorted({a[1] for a in answers if a[1] != 'Solve_Succeeded'})) or '-'}), "
        f"{int(off.sum())} off by > {TOL_TIME:g} s; over the succeeded ones |ΔT| median "
        f"{np.median(dT[ok]) if ok.any() else math.nan:.1e} s (heading constant per interval), "
        f"{args.sub / rate_ipopt * 1e3 / args.sub:.1f} ms per solve."
    )
    met = ratio >= TARGET_SPEEDUP and np.max(miss) <= TOL_MISS and not bad_closed.any()
    repeats = 3 if args.quick else 10
    shooting_ms, T_one = _shooting_ms("propt_zermelo_one", repeats)
    betts_ms, T_betts = _shooting_ms("betts2010_ex10_148", repeats)
    print(
        f"- shooting on a smooth non-linear field (PROPT zermeloOne, w = exp(−x² − y² + 0.25)),"
        f" whole solve with its fan of extremals: {shooting_ms:.1f} ms per solve, "
        f"T = {T_one:.10f} s (target {TARGET_SHOOTING_MS:g} ms: "
        f"{'met' if shooting_ms <= TARGET_SHOOTING_MS else 'NOT met'})"
    )
    print(
        f"- shooting on the linear shear (Betts Ex. 10.148, by shooting, not the closed form): "
        f"{betts_ms:.1f} ms per solve, T = {T_betts:.10f} s (target {TARGET_SHOOTING_MS:g} ms: "
        f"{'met' if betts_ms <= TARGET_SHOOTING_MS else 'NOT met'})"
    )
    print()
    print(
        f"targets (closed form ≥ {TARGET_SPEEDUP:g}× IPOPT solves/s, ODE miss ≤ {TOL_MISS:g}, "
        f"100 % closed-form success): {'MET' if met else 'NOT MET'}"
        + (" [--quick: IPOPT subsample of 10]" if args.quick else "")
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
