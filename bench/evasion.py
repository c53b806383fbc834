"""Benchmark: evasion from one sensor at constant speed (Problem B of seed 003, Galyaev,
Lysenko, Yakhno 2022, §5).

    python bench/evasion.py [--n N] [--solves M] [--verify K] [--seed S] [--quick]

(a) Existence map (Lemma 10, Figs. 13–14): sensor at the origin, A = (50, 0), ν = 35°,
    B on an N × N grid of [−300, 300]² (a node at the sensor has none), each B through the
    winding of least risk (the working region, `evasion_region.working_angle`), answered
    by `evasion_region.exists` in one vectorised call (best of several repeats). Target:
    N = 1000 in under 2 s. The map is checked against actually solving at a random
    subsample of 200 grid points (exists ⇔ the solver finds a path).
(b) Constant-speed solves: M random end points (fixed seed; r_B/r_A log-uniform in
    [0.05, 20], any φ_B, ν uniform in [0, π), T in [0.1, 100]) through the working
    region's winding: the root alone (`evasion_speed.path_for`, a path object without
    samples), and the whole `solve` with the winding chosen among the candidates and
    1001 trajectory samples. Of the solved ones, K are re-flown by the verification
    (`solve_ivp` DOP853, rtol 1e-13): failures and the largest error per tolerance.

It is a benchmark, not a test: it always exits 0 and states whether the 2 s target is met.
"""

from __future__ import annotations

import argparse
import math
import time

import numpy as np

from _machine import machine
from flightopt.problems.evasion import Evasion
from flightopt.result import Status
from flightopt.solvers.closed_form import evasion_general as general
from flightopt.solvers.closed_form import evasion_region as region
from flightopt.solvers.closed_form import evasion_speed as es
from flightopt.verification.evasion import verify

R_A, NU_MAP, HALF = 50.0, math.radians(35.0), 300.0
TARGET_MAP_S = 2.0


def best_time(fn, repeats):
    best = math.inf
    for _ in range(repeats):
        t0 = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t0)
    return best, out


def existence_map(n):
    """Working-region winding and existence for the n × n grid (one vectorised pass)."""
    x = np.linspace(-HALF, HALF, n)
    X, Y = np.meshgrid(x, x)
    ratio, phi = np.hypot(X, Y) / R_A, np.arctan2(Y, X)
    dphi = region.working_angle(NU_MAP, ratio, phi)
    return X, Y, ratio, dphi, region.exists(NU_MAP, ratio, dphi)


def check_map(rng, X, Y, ratio, dphi, mask, count):
    """Solve at `count` random grid points; points within 1e-9 of a boundary are skipped."""
    idx = rng.choice(X.size, count, replace=False)
    disagree = checked = 0
    for i in idx:
        x, y, q, d = X.flat[i], Y.flat[i], ratio.flat[i], dphi.flat[i]
        b = region.boundaries(NU_MAP, min(q, 1 / q))
        theta = d if q < 1 else -d
        gaps = [abs(theta - b["phi1"]), abs(theta - b["phi2"])]
        if q == 0.0 or np.nanmin(gaps) < 1e-9 or q == 1.0:
            continue
        k = round((d - math.atan2(y, x)) / (2 * math.pi))
        r = es.solve(Evasion((R_A, 0.0), (x, y), 1.0, NU_MAP, winding=k))
        disagree += bool(mask.flat[i]) != (r.status is Status.UNVERIFIED)
        checked += 1
    return checked, disagree


def random_problems(rng, m):
    out = []
    while len(out) < m:
        r_a = 10 ** rng.uniform(0, 3)
        ratio = 10 ** rng.uniform(math.log10(0.05), math.log10(20))
        phi_a, phi_b = rng.uniform(-math.pi, math.pi, 2)
        nu, T = rng.uniform(0, math.pi), 10 ** rng.uniform(-1, 2)
        start = (r_a * math.cos(phi_a), r_a * math.sin(phi_a))
        target = (r_a * ratio * math.cos(phi_b), r_a * ratio * math.sin(phi_b))
        out.append(Evasion(start, target, T, nu))
    return out


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--n", type=int, default=1000, help="grid side (default 1000)")
    parser.add_argument("--solves", type=int, default=1000, help="random end points")
    parser.add_argument("--verify", type=int, default=100, help="of those, re-flown")
    parser.add_argument("--seed", type=int, default=20240601, help="RNG seed")
    parser.add_argument("--repeats", type=int, default=5, help="map timing repeats")
    parser.add_argument("--quick", action="store_true", help="200 solves, 20 re-flown")
    args = parser.parse_args(argv)
    if args.quick:
        args.solves, args.verify, args.repeats = 200, 20, 2
    args.verify = min(args.verify, args.solves)
    rng = np.random.default_rng(args.seed)
    print(
        f"Evasion benchmark (Problem B, constant speed): map {args.n} × {args.n} "
        f"(A = ({R_A:g}, 0), ν = 35°, B in [−{HALF:g}, {HALF:g}]²), {args.solves} random "
        f"solves, {args.verify} re-flown, seed = {args.seed}"
    )
    print(f"machine: {machine()}")

    t_map, (X, Y, ratio, dphi, mask) = best_time(lambda: existence_map(args.n), args.repeats)
    checked, disagree = check_map(rng, X, Y, ratio, dphi, mask, 200)

    problems = random_problems(rng, args.solves)
    geoms = [es.geometry(p) for p in problems]
    angles = [float(region.working_angle(g.nu, g.r_b / g.r_a, g.phi_b - g.phi_a)) for g in geoms]

    def roots():
        return [es.path_for(g, d) for g, d in zip(geoms, angles, strict=True)]

    t_root, paths = best_time(roots, 1)
    found = [not isinstance(p, general.Infeasible) for p in paths]
    t0 = time.perf_counter()
    results = [es.solve(p) for p in problems]
    t_solve = time.perf_counter() - t0
    solved = [i for i, r in enumerate(results) if r.status is Status.UNVERIFIED]
    chosen = solved[: args.verify]
    worst: dict[str, float] = {}
    failures = 0
    t0 = time.perf_counter()
    for i in chosen:
        v = verify(problems[i], results[i])
        failures += not v.passed
        for key, err in v.errors.items():
            worst[key] = max(worst.get(key, 0.0), err / v.tolerances[key])
    t_verify = time.perf_counter() - t0

    print()
    print(
        f"(a) existence map: {args.n}×{args.n} = {args.n**2:,} end points in "
        f"{t_map:.3f} s ({args.n**2 / t_map:.3g} points/s), {100 * mask.mean():.1f} % with a "
        f"path; against solving at {checked} grid points: {disagree} disagree"
    )
    print(
        f"(b) root of F(z) = σσ_r C T per end point: {args.solves / t_root:.4g} /s "
        f"({sum(found)}/{args.solves} with a path through the working region's winding)"
    )
    print(
        f"    whole solve (winding chosen among the candidates, 1001 samples): "
        f"{args.solves / t_solve:.4g} /s ({len(solved)}/{args.solves} with a path)"
    )
    ratios = ", ".join(f"{k} {v:.1e}" for k, v in worst.items())
    print(
        f"    re-flown {len(chosen)} ({t_verify / max(len(chosen), 1) * 1e3:.0f} ms each): "
        f"{failures} failures; largest error / tolerance: {ratios}"
    )
    print()
    met = args.n >= 1000 and t_map < TARGET_MAP_S
    verdict = "MET" if met else ("NOT MET" if args.n >= 1000 else "not measured (n < 1000)")
    print(f"target (1000 × 1000 existence map in < {TARGET_MAP_S:g} s): {verdict}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
