"""The `flightopt` command: parse arguments, call the library, print, set the exit code.

Exit codes: 0 solved and verified; 2 bad input (scenario, arguments, method); 3 no
admissible solution (infeasible); 4 the solver or its verification failed; 1 `reproduce`
found a value it cannot reproduce; 70 an internal error (a bug: please report it);
130 interrupted (Ctrl-C). `sweep` exits 0 once every point has its row, whatever the
points' statuses (infeasible points are results; the summary counts them).
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from ._version import __version__
from .api import solve
from .errors import FlightoptError

EXIT_BAD_INPUT = 2
EXIT_INTERNAL = 70


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="flightopt",
        description="Optimal trajectories of flying vehicles, every answer verified.",
    )
    p.add_argument("--version", action="version", version=f"flightopt {__version__}")
    p.add_argument("--debug", action="store_true", help="show tracebacks of internal errors")
    sub = p.add_subparsers(dest="command", required=True)
    s = sub.add_parser("solve", help="solve a scenario file (TOML)")
    s.add_argument("scenario", help="path to the scenario file")
    s.add_argument("--method", help="override [solver] method (e.g. closed-form, shooting)")
    s.add_argument(
        "--intervals", type=int, help="override [solver] intervals (collocation mesh per phase)"
    )
    s.add_argument("--json", action="store_true", help="print one JSON object")
    s.add_argument("--plot", metavar="PNG", help="write a figure of the trajectory")
    s.add_argument("--path", metavar="CSV", help="write the trajectory samples as CSV")
    s.add_argument("--report", metavar="HTML", help="write a self-contained HTML report")
    s.add_argument(
        "--isochrones",
        action="store_true",
        help="draw the fronts of the extremal field at regular times on --plot and --report "
        "(Zermelo problems)",
    )
    g = sub.add_parser(
        "region", help="the existence region of the constant-speed evasion problem (seed 003)"
    )
    g.add_argument("--nu-deg", type=float, required=True, help="pattern offset ν in degrees")
    g.add_argument("--max-ratio", type=float, default=4.0, help="largest r_B/r_A (default 4)")
    g.add_argument("--points", type=int, default=400, help="grid points per axis (default 400)")
    g.add_argument("-o", "--output", metavar="PNG", required=True, help="write the figure")
    g.add_argument("--csv", metavar="CSV", help="also write the grid: ratio, dphi, exists")
    r = sub.add_parser("reproduce", help="recompute every published value")
    r.add_argument("--json", action="store_true", help="print a JSON list of rows")
    r.add_argument("--report", metavar="HTML", help="also write the table and figures as HTML")
    _report_parser(sub)
    from .sweep_cli import add_parsers as add_sweep_parsers

    add_sweep_parsers(sub)
    return p


def _write_figure(fig, path: str) -> None:
    target = Path(path)
    if not target.parent.exists():
        raise FlightoptError(f"--plot: folder does not exist: {target.parent}")
    try:
        fig.savefig(target, dpi=120)
    except (OSError, ValueError) as exc:
        raise FlightoptError(f"--plot: cannot write {target}: {exc}") from None


def _solve(args) -> int:
    from .io import scenario as scenario_io
    from .io.output import dumps, result_document
    from .reporting.text import result_summary

    try:
        scenario = scenario_io.load(args.scenario)
    except FlightoptError as exc:
        raise FlightoptError(f"{args.scenario}: {exc}") from None
    if args.isochrones:
        _check_isochrones(scenario, args)
    options = dict(scenario.options)
    if args.intervals is not None:
        if not 2 <= args.intervals <= scenario_io.MAX_INTERVALS:
            raise FlightoptError(f"--intervals must be from 2 to {scenario_io.MAX_INTERVALS}")
        options["intervals"] = args.intervals
    result = solve(scenario.problem, method=args.method or scenario.method, **options)
    document = result_document(result, scenario, args.scenario)
    if args.json:
        print(dumps(document))
    else:
        print(result_summary(result, scenario.problem, scenario.title))
    if args.report:
        _solve_report(document, result, scenario, args)
    if args.plot:
        if result.trajectory is None:
            print(f"no figure written: {result.message}", file=sys.stderr)
        else:
            from .plotting import figure

            fig = figure(result, scenario.problem, scenario.title, isochrones=args.isochrones)
            _write_figure(fig, args.plot)
            if not args.json:
                print(f"figure written to {args.plot}")
    if args.path:
        if result.trajectory is None:
            print(f"no path written: {result.message}", file=sys.stderr)
        else:
            from .io.output import trajectory_csv

            _write_text(trajectory_csv(result.trajectory), args.path, "--path")
    return result.status.exit_code


def _check_isochrones(scenario, args) -> None:
    """--isochrones draws on a Zermelo problem's --plot or --report, or is an error."""
    from .kinds import KINDS

    kind = getattr(scenario.problem, "kind", "")
    if kind not in KINDS or KINDS[kind].figure != "zermelo":
        raise FlightoptError(
            "--isochrones applies to Zermelo navigation only (it draws the fronts of its "
            f"extremals); {args.scenario} is a {kind or 'different'} problem"
        )
    if not (args.plot or args.report):
        raise FlightoptError("--isochrones draws on a figure: give --plot PNG or --report HTML")


def _write_text(text: str, path: str, option: str) -> None:
    target = Path(path)
    if not target.parent.exists():
        raise FlightoptError(f"{option}: folder does not exist: {target.parent}")
    try:
        target.write_text(text, encoding="utf-8")
    except OSError as exc:
        raise FlightoptError(f"{option}: cannot write {target}: {exc}") from None


def _reproduce(args) -> int:
    from .reporting.text import reproduce_table
    from .reproduce import case_results

    cases = case_results()
    table = [row for c in cases for row in c.rows]
    if args.json:
        print(json.dumps([r.as_dict() for r in table], indent=2))
    else:
        print(reproduce_table(table))
    if args.report:
        _reproduce_report(cases, args)
    return 1 if any(r.verdict == "mismatch" for r in table) else 0


def _report_parser(sub) -> None:
    """`flightopt report result.json -o out.html`: the HTML report of a saved result."""
    p = sub.add_parser(
        "report", help="write the HTML report of a result saved by solve --json, or of a sweep"
    )
    p.add_argument(
        "result",
        help="a JSON file written by `flightopt solve SCENARIO --json`, or a sweep's folder",
    )
    p.add_argument("-o", "--output", metavar="HTML", required=True, help="write the report")


def _report(args) -> int:
    if Path(args.result).is_dir():
        from .sweep_cli.report import sweep_report_html

        _write_text(sweep_report_html(Path(args.result)), args.output, "-o")
        print(f"report written to {args.output}")
        return 0
    from .io import result_json
    from .reporting.result_report import result_report

    data = result_json.read(args.result)
    _write_text(result_report(data), args.output, "-o")
    print(f"report written to {args.output}")
    return 0


def _solve_report(document, result, scenario, args) -> None:
    from .reporting.result_report import result_report

    report = result_report(document, result, scenario, isochrones=args.isochrones)
    _write_text(report, args.report, "--report")
    if not args.json:
        print(f"report written to {args.report}")


def _reproduce_report(cases, args) -> None:
    from .reporting.reproduce_report import reproduce_report

    _write_text(reproduce_report(cases), args.report, "--report")
    if not args.json:
        print(f"report written to {args.report}")


def _region(args) -> int:
    import math

    import numpy as np

    from .solvers.closed_form.evasion_region import exists

    if not (math.isfinite(args.nu_deg) and math.isfinite(args.max_ratio) and args.max_ratio > 0):
        raise FlightoptError("region: --nu-deg must be finite and --max-ratio > 0")
    if not 10 <= args.points <= 4000:
        raise FlightoptError("region: --points must be from 10 to 4000")
    nu = math.radians(args.nu_deg)
    ratio = np.linspace(args.max_ratio / args.points, args.max_ratio, args.points)
    # The working region around φ0 = ln(ratio)·ctg ν is about 2π wide; show [−π, π].
    dphi = np.linspace(-math.pi, math.pi, args.points)
    grid = exists(nu, ratio[None, :], dphi[:, None])
    from .plotting import region_figure

    _write_figure(region_figure(nu, ratio, dphi, grid), args.output)
    if args.csv:
        R, P = np.meshgrid(ratio, dphi)
        rows = ["ratio,dphi,exists"] + [
            f"{float(a)!r},{float(b)!r},{int(c)}"
            for a, b, c in zip(R.ravel(), P.ravel(), grid.ravel(), strict=True)
        ]
        _write_text("\n".join(rows) + "\n", args.csv, "--csv")
    share = float(np.mean(grid))
    print(f"existence region for ν = {args.nu_deg:g}°: a path exists for {share:.1%} of the grid")
    print(f"figure written to {args.output}" + (f", grid to {args.csv}" if args.csv else ""))
    return 0


def _sweep(args) -> int:
    from .sweep_cli import sweep_command

    return sweep_command(args, _write_text)


def _sweep_plot(args) -> int:
    from .sweep_cli import sweep_plot_command

    return sweep_plot_command(args, _write_figure)


def main(argv: list[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    try:
        commands = {"solve": _solve, "reproduce": _reproduce, "region": _region}
        commands["report"] = _report
        commands["sweep"] = _sweep
        commands["sweep-plot"] = _sweep_plot
        return commands[args.command](args)
    except FlightoptError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:  # output piped into `head` and the like: not an error
        import os

        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 0
    except Exception as exc:  # a bug: say so plainly instead of a traceback
        if args.debug:
            raise
        print(
            f"internal error: {type(exc).__name__}: {exc}\n"
            "This is a bug in flightopt; rerun with --debug and report the traceback.",
            file=sys.stderr,
        )
        return EXIT_INTERNAL


if __name__ == "__main__":
    sys.exit(main())
