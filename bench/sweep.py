"""Benchmark: parameter sweeps, end to end.

    python bench/sweep.py [--quick] [--points N]

(a) The landing envelope of the Resl 2016 vehicle over 10⁶ (altitude, velocity) points:
    `flightopt sweep` as a user runs it (a new process: start-up, probe, vectorised closed
    form, batch re-simulation of every answer, Parquet write), timed from outside, with
    1 and 2 workers. Target: under 5 s.
(b) A sweep of a solver that is not vectorised, Zermelo indirect shooting (PROPT
    zermeloOne field) over N start points (default 10⁴), with 1 and 2 worker processes:
    parallel efficiency T₁ / (2·T₂). Target: ≥ 80 % on 2 cores.
(c) The per-point overhead of the Dask path against the process pool: the same sweep of
    Zermelo closed-form solves (linear shear, ~10 ms each) on a 2-worker Dask
    LocalCluster and on a 2-process pool, in the same run; the cluster's start-up is not
    counted.

It is a benchmark, not a test: it always exits 0 and says whether the targets are met.
"""

from __future__ import annotations

import argparse
import json
import shutil
import subprocess
import sys
import tempfile
import time
from collections import Counter
from pathlib import Path

from _machine import machine

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = ROOT / "examples"
TARGET_ENVELOPE_S = 5.0
TARGET_EFFICIENCY = 0.8


def _write(folder: Path, base: str, text: str) -> Path:
    shutil.copy(EXAMPLES / base, folder / base)
    path = folder / f"sweep_{time.monotonic_ns()}.toml"
    path.write_text(f'base = "{base}"\n{text}', encoding="utf-8")
    return path


def envelope(folder: Path, side: int, workers: int) -> tuple[float, dict]:
    path = _write(
        folder,
        "soft_landing_resl_variable.toml",
        f"""[grid]
"initial.altitude" = {{ start = 1000, stop = 20000, num = {side} }}
"initial.velocity" = {{ start = -200, stop = 20, num = {side} }}
""",
    )
    out = folder / f"envelope_{workers}.parquet"
    command = [sys.executable, "-m", "flightopt", "sweep", str(path), "-o", str(out)]
    start = time.perf_counter()
    done = subprocess.run(
        [*command, "--json", "--workers", str(workers)], capture_output=True, text=True
    )
    elapsed = time.perf_counter() - start
    if done.returncode != 0:
        raise SystemExit(f"sweep failed: {done.stderr}")
    import pyarrow.parquet as pq

    summary = json.loads(done.stdout)
    summary["rows_read_back"] = pq.read_table(out, columns=["point"]).num_rows
    return elapsed, summary


def zermelo_shooting(folder: Path, points: int):
    from flightopt import sweep

    side = max(round(points**0.5), 1)
    path = _write(
        folder,
        "zermelo_bryson_ho.toml",
        f"""[grid]
"start.x" = {{ start = -2.2, stop = -1.8, num = {side} }}
"start.y" = {{ start = -0.2, stop = 0.2, num = {max(points // side, 1)} }}
"solver.method" = {{ values = ["shooting"] }}
""",
    )
    return sweep.load(path)


def zermelo_closed_form(folder: Path, points: int):
    from flightopt import sweep

    path = _write(
        folder,
        "zermelo_betts.toml",
        f"""[grid]
"start.x" = {{ start = 3.0, stop = 4.0, num = {points} }}
""",
    )
    return sweep.load(path)


def identical(a, b) -> bool:
    """Same rows but for the solve time (NaN equal to NaN)."""
    import math

    def same(x, y):
        return x == y or (
            isinstance(x, float) and isinstance(y, float) and math.isnan(x) and math.isnan(y)
        )

    rows_a, rows_b = (t.drop_columns(["solve_time"]).to_pylist() for t in (a, b))
    return len(rows_a) == len(rows_b) and all(
        all(same(ra[k], rb[k]) for k in ra) for ra, rb in zip(rows_a, rows_b, strict=True)
    )


def timed(spec, **kw) -> tuple[float, object]:
    from flightopt import sweep

    start = time.perf_counter()
    table = sweep.run(spec, **kw)
    return time.perf_counter() - start, table


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="small sizes (a smoke run)")
    parser.add_argument("--points", type=int, help="points of the shooting sweep (b)")
    args = parser.parse_args()
    side = 300 if args.quick else 1000
    shooting_points = args.points or (40 if args.quick else 10_000)
    dask_points = 100 if args.quick else 2000

    import distributed
    import pyarrow

    print(f"machine: {machine(pyarrow=pyarrow.__version__, dask=distributed.__version__)}")
    folder = Path(tempfile.mkdtemp(prefix="flightopt-bench-sweep-"))
    try:
        print(f"\n(a) landing envelope, {side * side:,} points, `flightopt sweep` end to end")
        for workers in (1, 2):
            elapsed, s = envelope(folder, side, workers)
            rate = s["points"] / elapsed
            met = (
                ("met" if elapsed <= TARGET_ENVELOPE_S else "NOT met")
                if side * side >= 1_000_000
                else "not judged below 10⁶ points"
            )
            print(
                f"  {workers} worker(s): {elapsed:.2f} s end to end ({rate:,.0f} points/s; "
                f"inside the command {s['seconds']:.2f} s), {s['chunks']} chunks, "
                f"statuses {s['statuses']}, rows read back {s['rows_read_back']:,} "
                f"(target {TARGET_ENVELOPE_S:g} s for 10⁶ points: {met})"
            )

        spec = zermelo_shooting(folder, shooting_points)
        print(f"\n(b) Zermelo shooting (zermeloOne field), {spec.size:,} start points")
        chunk = max(spec.size // 16, 1)
        t1, table1 = timed(spec, workers=1, chunk_size=chunk)
        t2, table2 = timed(spec, workers=2, chunk_size=chunk)
        efficiency = t1 / (2 * t2)
        statuses = dict(Counter(table1["status"].to_pylist()))
        same = identical(table1, table2)
        met = (
            ("met" if efficiency >= TARGET_EFFICIENCY else "NOT met")
            if spec.size >= 1000
            else "not judged: too few points to amortise starting the workers"
        )
        print(
            f"  1 worker {t1:.2f} s ({1e3 * t1 / spec.size:.1f} ms a point), 2 workers "
            f"{t2:.2f} s: parallel efficiency {efficiency:.0%} (target "
            f"{TARGET_EFFICIENCY:.0%}: {met}); statuses {statuses}; tables identical: {same}"
        )

        spec = zermelo_closed_form(folder, dask_points)
        print(f"\n(c) Dask against the process pool, {spec.size:,} Zermelo closed-form points")
        chunk = max(spec.size // 20, 1)
        t_pool, pool_table = timed(spec, workers=2, chunk_size=chunk)
        with distributed.LocalCluster(
            n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0"
        ) as cluster:
            timed(spec, scheduler=cluster.scheduler_address, chunk_size=chunk)  # warm
            t_dask, dask_table = timed(spec, scheduler=cluster.scheduler_address, chunk_size=chunk)
        overhead = (t_dask - t_pool) / spec.size
        same = identical(pool_table, dask_table)
        print(
            f"  process pool {t_pool:.2f} s, Dask {t_dask:.2f} s (ratio {t_dask / t_pool:.2f}):"
            f" {1e3 * overhead:+.3f} ms a point, {1e3 * (t_dask - t_pool) / 20:+.1f} ms a "
            f"chunk; tables identical: {same}"
        )
    finally:
        shutil.rmtree(folder, ignore_errors=True)


if __name__ == "__main__":
    main()
