"""Zermelo navigation on the sphere: the fastest route on the Earth through a wind field
(`[frame] kind = "sphere"` of a ``problem = "zermelo"`` scenario)."""

from ._kind import MethodEntry, ProblemKind, collocation

ROUTE = "flightopt.solvers.collocation.formulations.zermelo_route"
"""The route round no-fly zones (`obstacles`): collocation, then the exact chain of
extremals and boundary arcs."""

KIND = ProblemKind(
    name="zermelo-sphere",
    summary="Zermelo navigation on the sphere: the fastest route through winds on the Earth",
    problem="flightopt.problems.zermelo_sphere:ZermeloSphere",
    methods=(
        MethodEntry("shooting", "flightopt.solvers.shooting.zermelo"),
        *collocation(ROUTE),
    ),
    verifier="flightopt.verification.zermelo_sphere:verify",
    scenario="flightopt.io.scenario_zermelo",
    scenario_name="zermelo",
    figure="zermelo",
    examples=("zermelo_forecast.toml", "zermelo_ash_cloud.toml"),
)
