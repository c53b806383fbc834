"""Zermelo navigation: the minimum-time path through a wind field (MODELS.md §4)."""

from ._kind import MethodEntry, ProblemKind, collocation

ROUTE = "flightopt.solvers.collocation.formulations.zermelo_route"
"""The route round no-fly zones (`obstacles`): collocation, then the exact chain of
extremals and boundary arcs."""

KIND = ProblemKind(
    name="zermelo",
    summary="Zermelo navigation: the minimum-time heading through a wind field (MODELS.md §4)",
    problem="flightopt.problems.zermelo:Zermelo",
    methods=(
        MethodEntry("closed-form", "flightopt.solvers.closed_form.zermelo"),
        MethodEntry("shooting", "flightopt.solvers.shooting.zermelo"),
        *collocation(ROUTE),
    ),
    verifier="flightopt.verification.zermelo:verify",
    scenario="flightopt.io.scenario_zermelo",
    figure="zermelo",
    cases=("flightopt.problems.zermelo_cases:CASES",),
    evidence="flightopt.verification.evidence:zermelo",
    examples=("zermelo_betts.toml", "zermelo_bryson_ho.toml", "zermelo_vortex_grid.toml"),
)
