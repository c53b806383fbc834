"""Benchmark: Zermelo navigation on the sphere, flightopt's shooting against a hand-written
CasADi/IPOPT direct collocation of the same spherical problem, and a route across a real
forecast.

    python bench/zermelo_sphere.py [--repeats R] [--quick]

Problems (`ZermeloSphere`, R = 6371 km; φ̇ = (V cos ψ + v)/R, λ̇ = (V sin ψ + u)/(R cos φ)):

1. still air, V = 250 m/s, five routes: Prague → New York; Tokyo → San Francisco and
   Sydney → Santiago (both across ±180°); 80°N 0° → 80°N 170° (passes 0.9° from the
   pole) and 80°N 0° → 80°N 180° (straight over the pole). Exact T = great-circle time.
2. solid-body rotation u = U cos φ (`SolidBodyRotation`), V = 250 m/s, U = −50, 25, 50
   m/s on Prague → New York and U = 50 m/s on Tokyo → San Francisco. Exact T from the
   frame that turns with the air at Ω = U/R, where the air is still: T is the first
   root of V·T = R·σ(start, (φ_T, λ_T − Ω·T)), σ the central angle (scan + brentq).
3. three `LatLonExpression` jets, V = 150 m/s: a zonal jet u = 60 exp(−((lat − 45)/8)²)
   with it (New York → London) and against it (London → New York), and a meandering
   jet, axis 45 + 6 sin(3 lon), v = 0.3 u cos(3 lon). Reference: shooting's verified T.
4. the ECMWF 500 hPa forecast of `examples/zermelo_forecast.toml` (5° global grid, +6 h
   and +12 h, from the first valid time), V = 150 m/s: the example's Ponta Delgada →
   Dublin, and Dublin → Ponta Delgada, Reykjavik → Dublin, Lisbon → Ponta Delgada.
   Reference: shooting's verified T.

Solvers:

(a) shooting: `flightopt.solve(problem, method="shooting")`, the fan of extremals and the
    verification by re-simulation (DOP853) included; its shooting part alone is
    `result.stats["wall_time"]`. Failure: not `result.success`, or, where T is exact,
    |ΔT|/T > 1e-6.
(b) collocation, the peer: `casadi.Opti`, Hermite–Simpson (separated: states and heading
    at the nodes and the midpoints), N = 100 and 200 intervals, states (lat, lon) in
    radians, heading ψ free, T = T0·s with s a decision variable, minimise s. Guess: the
    great circle start → target (points and headings, longitudes unwrapped, the target's
    longitude taken on that side of ±180°), s = 1 (T0 = great-circle time). IPOPT
    tol 1e-10, max_iter 1000, print_level 0, `expand=True` (MX → SX) except for the
    forecast. The wind is the problem's own: `SolidBodyRotation` and `LatLonExpression`
    evaluated on CasADi symbols; the forecast rebuilt from the `Forecast`'s arrays as
    `casadi.interpolant("bspline")` per time slice (latitudes ascending, the global grid
    tiled one turn either side of its 0–360° longitudes), linear in time and held beyond
    the first and last times, as `Forecast` does (the two splines agree to 1e-8 m/s: both
    are not-a-knot interpolating cubics). Built once per problem and N: "build" is the
    Opti's construction and its first solve, in which CasADi expands the graph and
    creates the IPOPT instance; the timed solves follow, each from the guess. Failure:
    IPOPT's status not Solve_Succeeded, or |ΔT|/T_ref > 1e-6. The threshold is set by
    the transcription's error: Hermite–Simpson is fourth order, and on these smooth
    problems |ΔT|/T is 4e-12 to 4e-10 at N = 100 except on the route that passes 0.9°
    from the pole, where 1/cos φ is large (2.4e-8 at N = 100, 1.4e-9 at 200): 1e-6 is 40×
    above the worst of them, so it counts wrong answers, not the fixed mesh's error.
    The route straight over the pole is beyond a lat/lon transcription (λ jumps by 180°
    at the pole, where λ̇ = (V sin ψ + u)/(R cos φ) is unbounded); its failure is kept in
    the count, as a finding about the formulation (flightopt's shooting flies the
    Cartesian form, `problems.zermelo_sphere`).

Timing: best of R solves (default 3, 1 with --quick) per problem and solver, in one
process; the ratio collocation/shooting is that of the best times (shooting with its
verification). --quick: N = 100 only, R = 1, and one problem less of each group.

It is a benchmark, not a test: it always exits 0 and states whether the target is met
(the forecast route of the example in < 1 s, solve and verification), and the failures
of each solver.
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import time
from dataclasses import dataclass
from pathlib import Path

import casadi
import numpy as np
from scipy.optimize import brentq

import flightopt
from _machine import machine
from flightopt.io.scenario import load
from flightopt.problems.zermelo_sphere import LatLon, ZermeloSphere, central_angle

ROOT = Path(__file__).resolve().parents[1]
FORECAST = ROOT / "examples" / "zermelo_forecast.toml"
TOL_REL = 1e-6
"""|ΔT|/T_ref above which an answer is a failure (module docstring)."""
TARGET_FORECAST_S = 1.0
IPOPT = {"print_level": 0, "sb": "yes", "tol": 1e-10, "max_iter": 1000}
DEG = 180.0 / math.pi

PRAGUE, NEW_YORK, LONDON = LatLon(50.1, 14.4), LatLon(40.7, -74.0), LatLon(51.5, -0.1)
TOKYO, SAN_FRANCISCO = LatLon(35.7, 139.7), LatLon(37.6, -122.4)
SYDNEY, SANTIAGO = LatLon(-33.9, 151.2), LatLon(-33.4, -70.7)
PONTA_DELGADA, DUBLIN = LatLon(38.7, -27.2), LatLon(53.3, -6.3)
REYKJAVIK, LISBON = LatLon(64.1, -21.9), LatLon(38.7, -9.1)


@dataclass
class Case:
    group: str
    name: str
    problem: ZermeloSphere
    exact: float | None = None
    """The exact final time, s; None: shooting's verified T is the reference."""
    quick: bool = True
    """Whether --quick runs it."""


# -- the problems ----------------------------------------------------------------------


def solid_body_time(problem: ZermeloSphere) -> float:
    """The exact T in u = U cos φ: the first root of V·T = R·σ(start, target turned back
    by Ω·T), Ω = U/R (module docstring)."""
    V, R = problem.airspeed, problem.radius
    omega = problem.wind.equatorial_speed / R
    start, target = problem.start, problem.target

    def gap(T: float) -> float:
        lon = (target.lon - math.degrees(omega * T) + 180.0) % 360.0 - 180.0
        return V * T - R * central_angle(start, LatLon(target.lat, lon))

    step = problem.great_circle_time / 50.0
    lo = 0.0
    while gap(lo + step) < 0.0:
        lo += step
    return brentq(gap, lo, lo + step, xtol=1e-12, rtol=1e-15)


def cases() -> list[Case]:
    still = flightopt.wind.SolidBodyRotation(0.0)
    out = []
    for name, a, b, quick in (
        ("Prague → New York", PRAGUE, NEW_YORK, True),
        ("Tokyo → San Francisco (±180°)", TOKYO, SAN_FRANCISCO, True),
        ("Sydney → Santiago (±180°)", SYDNEY, SANTIAGO, False),
        ("80°N 0° → 80°N 170° (near pole)", LatLon(80.0, 0.0), LatLon(80.0, 170.0), True),
        ("80°N 0° → 80°N 180° (over pole)", LatLon(80.0, 0.0), LatLon(80.0, 180.0), True),
    ):
        p = ZermeloSphere(airspeed=250.0, wind=still, start=a, target=b)
        out.append(Case("still air", name, p, p.great_circle_time, quick))
    for U, a, b, label, quick in (
        (-50.0, PRAGUE, NEW_YORK, "Prague → New York", True),
        (25.0, PRAGUE, NEW_YORK, "Prague → New York", False),
        (50.0, PRAGUE, NEW_YORK, "Prague → New York", True),
        (50.0, TOKYO, SAN_FRANCISCO, "Tokyo → San Francisco", True),
    ):
        wind = flightopt.wind.SolidBodyRotation(U)
        p = ZermeloSphere(airspeed=250.0, wind=wind, start=a, target=b)
        out.append(Case("solid body", f"U = {U:+g}: {label}", p, solid_body_time(p), quick))
    jet = "60*exp(-((lat-45)/8)**2)"
    meander = "60*exp(-((lat-45-6*sin(3*lon*pi/180))/8)**2)"
    for name, u, v, a, b, quick in (
        ("zonal jet: New York → London", jet, "0", NEW_YORK, LONDON, True),
        ("zonal jet: London → New York", jet, "0", LONDON, NEW_YORK, False),
        (
            "meander: New York → London",
            meander,
            f"0.3*cos(3*lon*pi/180)*{meander}",
            NEW_YORK,
            LONDON,
            True,
        ),
    ):
        wind = flightopt.wind.LatLonExpression(u, v)
        p = ZermeloSphere(airspeed=150.0, wind=wind, start=a, target=b)
        out.append(Case("jet", name, p, None, quick))
    example = load(FORECAST).problem
    for name, a, b, quick in (
        ("example: Ponta Delgada → Dublin", None, None, True),
        ("Dublin → Ponta Delgada", DUBLIN, PONTA_DELGADA, True),
        ("Reykjavik → Dublin", REYKJAVIK, DUBLIN, False),
        ("Lisbon → Ponta Delgada", LISBON, PONTA_DELGADA, True),
    ):
        p = example if a is None else dataclasses.replace(example, start=a, target=b)
        out.append(Case("forecast", name, p, None, quick))
    return out


# -- the peer: Hermite–Simpson collocation with casadi.Opti -----------------------------


def _unit(lat, lon):
    return np.stack([np.cos(lat) * np.cos(lon), np.cos(lat) * np.sin(lon), np.sin(lat)])


def great_circle_guess(problem: ZermeloSphere, n_points: int):
    """Latitudes, unwrapped longitudes (rad) and headings (rad, from north, clockwise,
    unwrapped) at `n_points` equally spaced points of the great circle start → target."""
    a = np.array(problem.start.unit_vector())
    b = np.array(problem.target.unit_vector())
    sigma = central_angle(problem.start, problem.target)
    s = np.linspace(0.0, 1.0, n_points)[:, None]
    p = (np.sin((1 - s) * sigma) * a + np.sin(s * sigma) * b) / np.sin(sigma)
    d = (-np.cos((1 - s) * sigma) * a + np.cos(s * sigma) * b) / np.sin(sigma)  # tangent
    lat = np.arcsin(np.clip(p[:, 2], -1.0, 1.0))
    lon = np.unwrap(np.arctan2(p[:, 1], p[:, 0]))
    lon += 2 * math.pi * round((math.radians(problem.start.lon) - lon[0]) / (2 * math.pi))
    east = np.stack([-np.sin(lon), np.cos(lon), 0 * lon], axis=1)
    north = np.stack([-np.sin(lat) * np.cos(lon), -np.sin(lat) * np.sin(lon), np.cos(lat)], 1)
    heading = np.unwrap(np.arctan2(np.sum(d * east, 1), np.sum(d * north, 1)))
    return lat, lon, heading


def forecast_function(forecast) -> casadi.Function:
    """(lat, lon, t) → (u, v): the Forecast's not-a-knot bicubic splines rebuilt from its
    arrays as CasADi B-spline interpolants, linear in time, held beyond its edges."""
    lat_grid = np.asarray(forecast.latitudes, dtype=float)  # ascending
    lon_grid = np.asarray(forecast.longitudes, dtype=float)
    n = lon_grid.size
    if forecast.is_global:  # tiled one turn either side: an unwrapped λ stays on the grid
        index = np.arange(-n, 2 * n)
        columns, lon_grid = np.mod(index, n), lon_grid[np.mod(index, n)] + 360.0 * (index // n)
    else:
        columns = np.arange(n)
    times = [0.0] if forecast.times is None else [float(t) for t in forecast.times]
    u = np.asarray(forecast.u, dtype=float).reshape(len(times), lat_grid.size, n)
    v = np.asarray(forecast.v, dtype=float).reshape(len(times), lat_grid.size, n)
    phi, lam, t = (casadi.MX.sym(name) for name in ("lat", "lon", "t"))
    point = casadi.vertcat(
        casadi.fmin(casadi.fmax(phi * DEG, lat_grid[0]), lat_grid[-1]),
        lam * DEG
        if forecast.is_global
        else casadi.fmin(casadi.fmax(lam * DEG, lon_grid[0]), lon_grid[-1]),
    )
    slices = []
    for k in range(len(times)):
        pair = []
        for name, values in (("u", u), ("v", v)):
            data = values[k][:, columns].ravel(order="F")  # CasADi: first axis fastest
            spline = casadi.interpolant(f"{name}{k}", "bspline", [lat_grid, lon_grid], data)
            pair.append(spline(point))
        slices.append(pair)
    if len(times) == 1:
        wind_u, wind_v = slices[0]
    else:
        tc = casadi.fmin(casadi.fmax(t, times[0]), times[-1])
        wind_u = wind_v = 0
        for k, (su, sv) in enumerate(slices):  # hat functions: linear between the times
            left = times[k] - times[k - 1] if k > 0 else 1.0
            right = times[k + 1] - times[k] if k + 1 < len(times) else 1.0
            weight = casadi.if_else(
                tc < times[k],
                casadi.fmax(0, 1 - (times[k] - tc) / left),
                casadi.fmax(0, 1 - (tc - times[k]) / right),
            )
            wind_u, wind_v = wind_u + weight * su, wind_v + weight * sv
    return casadi.Function("forecast", [phi, lam, t], [wind_u, wind_v])


def wind_function(problem: ZermeloSphere) -> tuple[casadi.Function, bool]:
    """(lat, lon, t) → (u, v) as a CasADi function, and whether IPOPT may expand it."""
    wind = problem.wind
    if hasattr(wind, "latitudes"):  # a Forecast: not CasADi-able, rebuilt from its arrays
        return forecast_function(wind), False
    phi, lam, t = (casadi.SX.sym(name) for name in ("lat", "lon", "t"))
    u, v = wind.velocity(phi, lam, t)
    return casadi.Function("wind", [phi, lam, t], [u, v]), True


class Collocation:
    """Hermite–Simpson (separated form) on `intervals` intervals of the problem, built once
    (module docstring, solver b)."""

    def __init__(self, problem: ZermeloSphere, intervals: int) -> None:
        start = time.perf_counter()
        V, R = problem.airspeed, problem.radius
        m = 2 * intervals + 1  # nodes (even columns) and midpoints (odd)
        self.T0 = problem.great_circle_time
        wind, expand = wind_function(problem)
        opti = casadi.Opti()
        X = opti.variable(2, m)
        psi = opti.variable(1, m)
        s = opti.variable()
        T = self.T0 * s
        tau = np.linspace(0.0, 1.0, m)
        u, v = wind.map(m)(X[0, :], X[1, :], T * tau)
        F = T * casadi.vertcat(
            (V * casadi.cos(psi) + v) / R, (V * casadi.sin(psi) + u) / (R * casadi.cos(X[0, :]))
        )
        h = 1.0 / intervals
        xk, xm, xk1 = X[:, 0 : m - 1 : 2], X[:, 1:m:2], X[:, 2:m:2]
        fk, fm, fk1 = F[:, 0 : m - 1 : 2], F[:, 1:m:2], F[:, 2:m:2]
        opti.subject_to(xm == (xk + xk1) / 2 + h / 8 * (fk - fk1))
        opti.subject_to(xk1 - xk == h / 6 * (fk + 4 * fm + fk1))
        lat, lon, heading = great_circle_guess(problem, m)
        opti.subject_to(X[:, 0] == [lat[0], lon[0]])
        opti.subject_to(X[:, m - 1] == [lat[-1], lon[-1]])
        opti.subject_to(s >= 0.05)
        opti.minimize(s)
        opti.solver("ipopt", {"print_time": False, "expand": expand}, IPOPT)
        self.opti, self.X, self.psi, self.s = opti, X, psi, s
        self.guess = np.vstack([lat, lon]), heading
        self.first = self.solve()  # CasADi builds the IPOPT instance (and expands) here
        self.build_time = time.perf_counter() - start

    def solve(self) -> tuple[float, str, int]:
        """T, IPOPT's return status, iterations; from the great-circle guess."""
        opti = self.opti
        opti.set_initial(self.X, self.guess[0])
        opti.set_initial(self.psi, self.guess[1])
        opti.set_initial(self.s, 1.0)
        try:
            value = opti.solve().value(self.s)
        except RuntimeError:  # IPOPT did not succeed; CasADi raises
            value = opti.debug.value(self.s)
        stats = opti.stats()
        return float(value) * self.T0, str(stats["return_status"]), int(stats["iter_count"])


# -- the runs ----------------------------------------------------------------------------


def best_of(fn, repeats: int):
    """(best wall time, last answer) of `repeats` calls."""
    best, answer = math.inf, None
    for _ in range(repeats):
        start = time.perf_counter()
        answer = fn()
        best = min(best, time.perf_counter() - start)
    return best, answer


def run_shooting(case: Case, repeats: int) -> dict:
    shoot = math.inf

    def solve():
        nonlocal shoot
        result = flightopt.solve(case.problem, method="shooting")
        shoot = min(shoot, float(result.stats.get("wall_time", math.nan)))
        return result

    wall, result = best_of(solve, repeats)
    T = float(result["final_time"]) if result.success else math.nan
    return {"wall": wall, "shoot": shoot, "T": T, "ok": bool(result.success), "why": result.message}


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--repeats", type=int, default=None, help="timing repeats (3; 1 quick)")
    parser.add_argument("--quick", action="store_true", help="N = 100 only, R = 1, fewer")
    args = parser.parse_args(argv)
    repeats = args.repeats or (1 if args.quick else 3)
    meshes = (100,) if args.quick else (100, 200)

    print(
        "Zermelo on the sphere: shooting (flightopt.solve, with its verification) against "
        f"a CasADi/IPOPT Hermite–Simpson collocation (N = {', '.join(map(str, meshes))}); "
        f"best of {repeats}; failure: not success, or |ΔT|/T_ref > {TOL_REL:g}"
        + (" [--quick]" if args.quick else "")
    )
    print(f"machine: {machine(CasADi=casadi.__version__)}")
    all_cases = [c for c in cases() if c.quick or not args.quick]
    flightopt.solve(all_cases[0].problem, method="shooting")  # warm-up: imports, first calls

    rows, failures = [], {"shooting": [], **{f"HS-{n}": [] for n in meshes}}
    forecast_time = math.nan
    for case in all_cases:
        shot = run_shooting(case, repeats)
        ref = case.exact if case.exact is not None else shot["T"]
        err = abs(shot["T"] - ref) / ref if case.exact is not None else 0.0
        bad = not shot["ok"] or not err <= TOL_REL
        if bad:
            why = shot["why"] if not shot["ok"] else f"|ΔT|/T = {err:.1e}"
            failures["shooting"].append(f"{case.name}: {why}")
        if case.group == "forecast" and case.name.startswith("example"):
            forecast_time = shot["wall"]
        row = {
            "case": case,
            "T": ref,
            "shoot": shot,
            "shoot_err": err if case.exact is not None else None,
            "shoot_bad": bad,
            "hs": {},
        }
        for n in meshes:
            colloc = Collocation(case.problem, n)
            wall, (T, status, iters) = best_of(colloc.solve, repeats)
            rel = abs(T - ref) / ref if math.isfinite(ref) else math.nan
            fail = status != "Solve_Succeeded" or not rel <= TOL_REL
            if fail:
                why = status if status != "Solve_Succeeded" else f"|ΔT|/T = {rel:.1e}"
                failures[f"HS-{n}"].append(f"{case.name}: {why}")
            row["hs"][n] = {
                "build": colloc.build_time,
                "wall": wall,
                "rel": rel,
                "status": status,
                "iters": iters,
                "fail": fail,
            }
        rows.append(row)
        _print_row(row, meshes, header=len(rows) == 1)

    print(
        "(shoot: result.stats['wall_time']; total: flightopt.solve with its verification; "
        "ΔT/T against T_ref, ! a failure; HS-N: best solve; build: Opti + first solve; it: "
        "IPOPT iterations; ×: HS solve / total)"
    )
    print()
    for name, items in failures.items():
        print(f"- {name} failures: {len(items)}" + ("" if not items else ": " + "; ".join(items)))
    for n in meshes:
        both = [r for r in rows if not r["hs"][n]["fail"] and not r["shoot_bad"]]
        if not both:
            continue
        total = [r["hs"][n]["wall"] / r["shoot"]["wall"] for r in both]
        alone = [r["hs"][n]["wall"] / r["shoot"]["shoot"] for r in both]
        build = [r["hs"][n]["build"] / r["shoot"]["wall"] for r in both]
        print(
            f"- HS-{n} / shooting, time ratios over the {len(both)} problems both solved: "
            f"solve / (shooting + verification) median {np.median(total):.2f}× "
            f"(range {min(total):.2f}–{max(total):.2f}×), solve / shooting alone median "
            f"{np.median(alone):.2f}×, (build + first solve) / (shooting + verification) "
            f"median {np.median(build):.2f}×; collocation faster on "
            f"{sum(t < 1 for t in total)} of {len(both)}"
        )
    exact = [r["shoot_err"] for r in rows if r["shoot_err"] is not None and not r["shoot_bad"]]
    if exact:
        print(f"- shooting against the exact T: max |ΔT|/T = {max(exact):.1e}")
    met = forecast_time < TARGET_FORECAST_S
    print(
        f"- forecast route (Ponta Delgada → Dublin, 500 hPa): {forecast_time:.3f} s "
        f"(solve + verification)"
    )
    print()
    print(
        f"target (forecast route < {TARGET_FORECAST_S:g} s, solve + verification): "
        f"{'MET' if met else 'NOT MET'}; shooting failures: {len(failures['shooting'])}"
    )
    return 0


COLUMNS = "{:<10} {:<34} {:>13} {:>9} {:>9} {:>8}"


def _print_row(row: dict, meshes, header: bool) -> None:
    if header:
        head = COLUMNS.format("group", "problem", "T_ref (s)", "shoot s", "total s", "ΔT/T")
        head += "".join(
            f" | {'HS-' + str(n) + ' s':>9} {'build s':>7} {'ΔT/T':>8} {'it':>4} {'×':>6}"
            for n in meshes
        )
        print()
        print(head)
        print("-" * len(head))
    case, shot = row["case"], row["shoot"]
    err = "ref" if row["shoot_err"] is None else f"{row['shoot_err']:.1e}"
    if row["shoot_bad"]:
        err += "!"
    line = COLUMNS.format(
        case.group, case.name, f"{row['T']:.4f}", f"{shot['shoot']:.3f}", f"{shot['wall']:.3f}", err
    )
    for n in meshes:
        hs = row["hs"][n]
        rel = f"{hs['rel']:.1e}" + ("!" if hs["fail"] else "")
        line += (
            f" | {hs['wall']:>9.3f} {hs['build']:>7.2f} {rel:>8} {hs['iters']:>4} "
            f"{hs['wall'] / shot['wall']:>6.1f}"
        )
    print(line, flush=True)


if __name__ == "__main__":
    raise SystemExit(main())
