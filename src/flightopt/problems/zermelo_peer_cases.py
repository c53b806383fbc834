"""The planar problems of a peer's collection, as flightopt Zermelo problems (data only).

The peer is the extremal-field planner dabry (github.com/dabry-route/dabry, GPL-3.0).
Its problems are `NavigationProblem.from_name` in ``dabry/problem.py`` (commit
109002a1ef3fb4ac0837f8db2d23d712dbfad882); their flow fields are the classes of
``dabry/flowfield.py`` (commit 1275d547017c6fa007a31b69f2d0f7a04d63c9ad). Only the
formulas and the numbers (start, target, airspeed ``srf``, field parameters) are taken,
written out below as `Expression` formulas in x, y, t; no code of the peer is used.

How dabry's fields read as formulas (``k = Γ/(2π)``, ``r`` the distance to a centre):

- ``GyreFF(xc, yc, λx, λy, A)``: u = −A sin(2π(x−xc)/λx) cos(2π(y−yc)/λy),
  v = A cos(2π(x−xc)/λx) sin(2π(y−yc)/λy);
- ``RankineVortexFF(c, Γ, R)``: (u, v) = k (−(y−yc), x−xc) / max(r², R²) (solid-body
  rotation inside the core, potential vortex outside); a moving one interpolates its
  centre linearly between samples evenly spaced over [t_start, t_end] and holds the
  end values outside that window;
- ``VortexFF(c, Γ)``: the point vortex k (−(y−yc), x−xc) / r²;
- ``StateLinearFF`` / ``LinearFFT``: (u, v) = (G0 + G1 t)(r − r0) + w0;
- ``PointSymFF(c, γ, ω)``: (u, v) = [[γ, −ω], [ω, γ]] (r − c);
- ``RadialGaussFF(c, R, σ, vmax)``: radially outward, speed vmax exp(−ln²(r/R)/(2σ²));
- ``TrapFF(w, c(t), R, rel_wid = 0.05)``: radially inward, speed w / (1 + exp(−4 (r − R) /
  (R rel_wid))), about a centre c(t) interpolated between 40 samples over [0, 4];
- ``BandFF(origin, direction, w, width)``: w inside the band |(r − origin) × direction| <
  width/2, 0 outside (dabry marks it non-differentiable and samples it on a grid).

Deviations, each too small to matter or forced by a formula needing derivatives:

- ``stream``: the band's edges are smoothed, u = −(tanh((y − 2)/δ) − tanh((y − 3)/δ))/2
  with δ = BAND_EDGE (dabry's is a step, sampled on its grid);
- ``trap``: the distance to the centre is sqrt(|r − c|² + 1e-18) (the exact one has no
  derivative at the centre, where the vehicle starts; the field there is ~1e-35 m/s); the
  peer's hack that drops the next sample when the interpolation weight is below 1e-3 is
  left out (plain linear interpolation of the centre);
- ``three_vortices``: dabry puts circular obstacles of radius 0.1 around its three point
  vortices; flightopt has no obstacles, so the problem here is the unconstrained one (the
  fastest path keeps clear of the vortices by itself);
- ``chertovskih`` (a state-constrained problem in dabry, its border being the frame) is
  left out, as are the problems with obstacles only, on the sphere or on data files.
"""

from __future__ import annotations

from dataclasses import dataclass

from ..models.wind_expression import Expression
from .zermelo import Point, Zermelo

SOURCE = (
    "dabry-route/dabry, dabry/problem.py NavigationProblem.from_name (commit 109002a1), "
    "fields from dabry/flowfield.py (commit 1275d547)"
)
BAND_EDGE = 0.05
"""The width (m) over which the smoothed counter-current band of ``stream`` switches on."""


@dataclass(frozen=True)
class PeerCase:
    """One problem of the peer's collection: its name there, what it is, the problem."""

    id: str
    description: str
    problem: Zermelo
    source: str = SOURCE


def _n(value: float) -> str:
    """A number as formula text (repr: exact round trip, parenthesised if negative)."""
    text = repr(float(value))
    return f"({text})" if value < 0 else text


def _gyre(xc: float, yc: float, wx: float, wy: float, amplitude: float) -> Expression:
    ax = f"(2*pi*(x - {_n(xc)})/{_n(wx)})"
    ay = f"(2*pi*(y - {_n(yc)})/{_n(wy)})"
    a = _n(amplitude)
    return Expression(f"-{a}*sin({ax})*cos({ay})", f"{a}*cos({ax})*sin({ay})")


def _ramp(a: float, b: float) -> str:
    """a + (b − a)·clip(t, 0, 1): a centre coordinate moving linearly over 0 ≤ t ≤ 1 (the
    window of dabry's moving vortices), then held."""
    return f"({_n(a)}{round(b - a, 12):+}*min(max(t, 0), 1))"


def _vortex_terms(xc: str, yc: str, circulation: float, core: float | None) -> tuple[str, str]:
    """u and v of one vortex about (xc, yc): Rankine with core radius `core`, or a point
    vortex (core None)."""
    r2 = f"(x - {xc})**2 + (y - {yc})**2"
    den = f"({r2})" if core is None else f"max({r2}, {core!r}**2)"
    k = f"{_n(circulation)}/(2*pi)"
    return f"-{k}*(y - {yc})/{den}", f"{k}*(x - {xc})/{den}"


def _sum(terms: list[tuple[str, str]]) -> Expression:
    return Expression(" + ".join(u for u, _ in terms), " + ".join(v for _, v in terms))


def _radial_gauss(xc: float, yc: float, radius: float, sdev: float, vmax: float):
    r = f"sqrt((x - {_n(xc)})**2 + (y - {_n(yc)})**2)"
    speed = f"{_n(vmax)}*exp(-log({r}/{_n(radius)})**2/(2*{sdev!r}**2))"
    return f"{speed}*(x - {_n(xc)})/{r}", f"{speed}*(y - {_n(yc)})/{r}"


def _trap() -> Expression:
    """TrapFF(2, c(t), 0.2, t_end = 4): 40 centre samples at t_j = 4j/39, c_j = (0, 0)
    but c_{5+k} = (0.05 k, 0) for k = 0 … 29."""
    s = "(39*t/4)"  # the sample index as a continuous variable
    xc = f"(0.05*max(0, min({s} - 5, 29, 29*(35 - {s}))))"
    r2 = f"((x - {xc})**2 + y**2)"
    r = f"sqrt({r2} + 1e-18)"
    pull = f"2/(1 + exp(-400*({r} - 0.2)))"  # 4/(R·rel_wid) = 4/0.01
    return Expression(f"-{pull}*(x - {xc})/{r}", f"-{pull}*y/{r}")


def _case(name, description, airspeed, wind, start, target) -> PeerCase:
    return PeerCase(name, description, Zermelo(airspeed, wind, Point(*start), Point(*target)))


_FOUR = ((0.5, 0.5, 1.0), (0.5, 0.2, -1.0), (0.5, -0.2, 1.5), (0.5, -0.5, -1.5))
_MOVING = ((0.2, -0.3, 0.1), (0.4, -0.1, 0.5), (0.6, 0.4, -0.2), (0.8, 0.2, -0.4))
"""four_vortices: (xc, yc, Γ), core 0.1; moving_vortices: (xc, y at t = 0, y at t = 1)."""

CASES: tuple[PeerCase, ...] = (
    _case("linear", "shear u = y", 1.0, Expression("y", "0"), (0, 0), (1, 0)),
    _case(
        "gyre",
        "gyre of Kularatne 2016: GyreFF(0.5, 0.5, 2, 2, 1)",
        1.0,
        _gyre(0.5, 0.5, 2.0, 2.0, 1.0),
        (0.6, 0.6),
        (2.4, 2.4),
    ),
    _case(
        "gyre_li2020",
        "gyre of Li 2020: GyreFF(0, 0, 500, 500, 1), airspeed 0.6",
        0.6,
        _gyre(0.0, 0.0, 500.0, 500.0, 1.0),
        (125, 125),
        (375, 375),
    ),
    _case(
        "gyre_rhoads2010",
        "gyre of Rhoads 2010: GyreFF(0, −0.5, 2, 2, 2), the time-to-go jumps at the origin",
        1.0,
        _gyre(0.0, -0.5, 2.0, 2.0, 2.0),
        (0, 0.25),
        (0.03, -0.25),
    ),
    _case(
        "point_symmetric_techy2011",
        "point-symmetric source of Techy 2011: (u, v) = (x − 0.5, y − 0.3)",
        1.0,
        Expression("x - 0.5", "y - 0.3"),
        (0, 0),
        (1, 0),
    ),
    _case(
        "three_vortices",
        "three point vortices Γ = 1, −1, 1 at (0.5, 0.5), (0.5, 0), (0.5, −0.5)",
        1.0,
        _sum(
            [
                _vortex_terms("0.5", _n(yc), g, None)
                for yc, g in ((0.5, 1.0), (0.0, -1.0), (-0.5, 1.0))
            ]
        ),
        (0, 0),
        (1, 0),
    ),
    _case(
        "three_obstacles",
        "three outward-blowing Gaussian rings (vmax 5) in a uniform (0.1, 0.1)",
        1.0,
        _sum([("0.1", "0.1")] + [_radial_gauss(0.5, yc, 0.1, 0.1, 5.0) for yc in (0.0, 0.1, -0.1)]),
        (0, 0),
        (1, 0),
    ),
    _case(
        "big_rankine",
        "inside the core of a Rankine vortex (Γ = −1, R = 1) at airspeed 0.01: loops",
        0.01,
        _sum([_vortex_terms("0.5", "0.5", -1.0, 1.0)]),
        (0.2, 0.5),
        (1.3, 0.5),
    ),
    _case(
        "four_vortices",
        "four Rankine vortices Γ = 1, −1, 1.5, −1.5 (R = 0.1) on x = 0.5",
        1.0,
        _sum([_vortex_terms("0.5", _n(yc), g, 0.1) for _, yc, g in _FOUR]),
        (0, 0),
        (1, 0),
    ),
    _case(
        "moving_vortex",
        "a Rankine vortex (Γ = −1, R = 0.1) moving from (0.5, −0.4) to (0.5, 0.4), t ≤ 1",
        1.0,
        _sum([_vortex_terms("0.5", _ramp(-0.4, 0.4), -1.0, 0.1)]),
        (0, 0),
        (1, 0),
    ),
    _case(
        "linear_time_varying",
        "time-varying shear u = (3 − 3t) y",
        1.0,
        Expression("(3 - 3*t)*y", "0"),
        (0, 0),
        (1, 0),
    ),
    _case(
        "moving_vortices",
        "four small moving vortices (Γ = −1/5, R = 1e-3) crossing the way, t ≤ 1",
        1.0,
        _sum([_vortex_terms(_n(xc), _ramp(y0, y1), -0.2, 1e-3) for xc, y0, y1 in _MOVING]),
        (0, 0),
        (1, 0),
    ),
    _case(
        "trap",
        "a moving bubble of still air in an inward flow at twice the airspeed",
        1.0,
        _trap(),
        (0, 0),
        (1, 0),
    ),
    _case(
        "stream",
        "a band 2 < y < 3 of counter-current u = −1 (the airspeed), after Subramani 2016",
        1.0,
        Expression(f"-0.5*(tanh((y - 2)/{BAND_EDGE}) - tanh((y - 3)/{BAND_EDGE}))", "0"),
        (1, 1),
        (4, 4),
    ),
)
