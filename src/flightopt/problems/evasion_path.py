"""A given path for problem A of seed 003: the speed on a fixed path (Galyaev, Lysenko,
Yakhno 2022, §4; MODELS.md §5).

The paper fixes a smooth path by a parameter p ∈ [0, 1], in Cartesian form (x(p), y(p))
or polar form (r(p), φ(p)) (§4, Fig. 3), or — here — by a table of points. Symbols: the
path is the complex curve z(p) = x(p) + i·y(p); seen from the sensor s,

    ln(z − s) = ρ + iφ,   ρ = ln r,   φ the polar angle, unwrapped along the path,

so w(p) = ρ(p) + iφ(p) is the paper's path in the (ρ, φ) plane (Fig. 4a), and

    w' = z'/(z − s) = ρ' + iφ',   β = arg w' = atan2(φ', ρ'),   β' = Im(z''/z' − z'/(z − s)).

β is eq. (2.3) after the substitution ρ = ln r, β = arctg(φ̇/ρ̇) (the angle between the
velocity and the line from the sensor, the tangent angle in the (ρ, φ) plane, Fig. 4b);
atan2 and unwrapping make it the continuous direction of motion, which Remark 1 and
Corollary 1 need: β_min and β_max are its extremes on the path.

The path objects are frozen dataclasses that know only their geometry (finite values, at
least 4 table points, a tangent that never vanishes); `seen_from(sensor)` returns the
`SensorView` that checks the path keeps off the sensor and computes ρ, φ, β.
"""

from __future__ import annotations

import bisect
import cmath
import math
from collections.abc import Sequence
from dataclasses import dataclass, field, fields
from typing import Protocol

import numpy as np
from scipy.interpolate import CubicSpline
from scipy.optimize import brentq, minimize_scalar

from ..errors import InvalidInputError

MIN_POINTS = 4
"""Fewest table points: the not-a-knot cubic spline needs four (with three it is one
parabola, with two a line)."""

CHECK_SAMPLES = 2049
"""Uniform samples of p on which a path is checked before local refinement."""

TANGENT_FLOOR = 1e-9
"""|z'(p)| below this fraction of its maximum counts as a vanishing tangent."""

REFINE_BELOW = 0.05
"""Only sampled local minima below this fraction of the maximum are refined (|z'|, the
distance to the sensor, |β'|): between samples 1/2048 apart a smooth path cannot dip
from there to zero."""

SENSOR_CLEARANCE = 1e-9
"""A distance to the sensor below this fraction of the path's largest distance counts as
passing through it (ρ = ln r → −∞ there)."""

MAX_STEP = 0.2
"""Largest change of ρ, φ or β between neighbouring nodes of a view's grid (also as
estimated from the rates at both nodes): well below π, so that unwrapping between nodes
is unambiguous, and the path in the (ρ, φ) plane is resolved in steps of at most 0.2."""

MAX_NODES = 2**18
"""Grid nodes at most; a path that needs more turns too fast about the sensor."""


def _curve_formulas():
    """`models.path_expression.CurveFormulas`, imported when a formula path is built:
    it needs CasADi, which `import flightopt` should not load."""
    from ..models.path_expression import CurveFormulas

    return CurveFormulas


class GivenPath(Protocol):
    """What the speed-on-path solver needs of a path (every class in this module)."""

    key: str

    def evaluate(self, p) -> tuple[np.ndarray, ...]: ...

    def evaluate_scalar(self, p: float) -> tuple[float, ...]: ...

    @property
    def breakpoints(self) -> tuple[float, ...]: ...

    def seen_from(self, sensor=(0.0, 0.0)) -> SensorView: ...


class _Curve:
    """Shared behaviour: `evaluate(p)` gives (x, y, x', y', x'', y'') on arrays."""

    key: str

    def evaluate(self, p) -> tuple[np.ndarray, ...]:
        raise NotImplementedError

    def evaluate_scalar(self, p: float) -> tuple[float, ...]:
        raise NotImplementedError

    @property
    def breakpoints(self) -> tuple[float, ...]:
        """Interior p where the curve's third derivative may jump (an integrator that
        flies the path should restart there)."""
        return ()

    def position(self, p):
        """(x(p), y(p))."""
        x, y, *_ = self.evaluate(np.asarray(p, dtype=float))
        return x, y

    def tangent(self, p):
        """(dx/dp, dy/dp)."""
        _, _, dx, dy, _, _ = self.evaluate(np.asarray(p, dtype=float))
        return dx, dy

    def samples(self, n: int = 400) -> dict[str, np.ndarray]:
        """p, x, y, dx/dp, dy/dp at `n` equally spaced p."""
        p = np.linspace(0.0, 1.0, n)
        x, y, dx, dy, _, _ = self.evaluate(p)
        return {"p": p, "x": x, "y": y, "dx": dx, "dy": dy}

    def seen_from(self, sensor=(0.0, 0.0)) -> SensorView:
        """The path in log-polar coordinates about `sensor` ((x, y) or a Point)."""
        s = sensor_xy(sensor)
        views = self.__dict__.setdefault("_views", {})
        if s not in views:
            views[s] = SensorView(self, s)
        return views[s]

    def polar(self, p, sensor=(0.0, 0.0)):
        """(ρ, φ) = (ln r, unwrapped polar angle) about `sensor`."""
        return self.seen_from(sensor).polar(p)

    def beta(self, p, sensor=(0.0, 0.0)):
        """β(p) = atan2(φ', ρ'), unwrapped along the path (rad)."""
        return self.seen_from(sensor).beta(p)

    def _check(self, names: tuple[str, str]) -> None:
        """Finite everywhere and a tangent that never vanishes, or `InvalidInputError`."""
        p = np.linspace(0.0, 1.0, CHECK_SAMPLES)
        values = self.evaluate(p)
        _check_finite(values, names, p)
        speed = np.hypot(values[2], values[3])
        if not speed.max() > 0:
            raise InvalidInputError(self.key, "is a single point: its tangent is zero everywhere")
        floor = TANGENT_FLOOR * float(speed.max())

        def norm(q: float) -> float:
            _, _, dx, dy, _, _ = self.evaluate_scalar(q)
            return math.hypot(dx, dy)

        for i in _local_minima(speed, REFINE_BELOW * float(speed.max())):
            q, value = _refine_minimum(norm, p, i)
            if not value > floor:
                raise InvalidInputError(
                    self.key,
                    f"its tangent (dx/dp, dy/dp) vanishes at p ≈ {q:.6g} (|dz/dp| = "
                    f"{value:.3g}): the path must be smooth with a non-zero tangent",
                )

    def __reduce__(self):
        """Pickle the definition, not the compiled functions (for multiprocessing)."""
        return (type(self), tuple(getattr(self, f.name) for f in fields(self)))


class _FormulaCurve(_Curve):
    """A curve from formulas: `_curve` (set in `__post_init__`) evaluates z, z', z''."""

    def evaluate(self, p):
        return self._curve(np.asarray(p, dtype=float))

    def evaluate_scalar(self, p: float):
        return self._curve(float(p))


@dataclass(frozen=True)
class FormulaPath(_FormulaCurve):
    """x(p), y(p) as formulas in p ∈ [0, 1] (m), e.g. ``FormulaPath("50 + 10*p", "20*p")``."""

    x: str
    y: str
    key: str = field(default="path", compare=False, repr=False)

    def __post_init__(self) -> None:
        names = (f"{self.key}.x", f"{self.key}.y")
        object.__setattr__(self, "_curve", _curve_formulas()(self.x, self.y, names))
        self._check(names)


@dataclass(frozen=True)
class PolarFormulaPath(_FormulaCurve):
    """r(p) (m, > 0) and φ(p) (rad) about the origin as formulas in p ∈ [0, 1].

    The curve is x = r cos φ, y = r sin φ; a `SensorView` recomputes ρ, φ about its sensor
    (so a sensor off the origin is allowed) with φ_A ∈ (−π, π]: the winding Δφ is the one
    written, φ(1) − φ(0), the absolute angles may differ from the formula's by 2πk.
    """

    r: str
    phi: str
    key: str = field(default="path", compare=False, repr=False)

    def __post_init__(self) -> None:
        names = (f"{self.key}.r", f"{self.key}.phi")
        curve = _curve_formulas()(self.r, self.phi, names, polar=True)
        object.__setattr__(self, "_curve", curve)
        p = np.linspace(0.0, 1.0, CHECK_SAMPLES)
        raw = _curve_formulas()(self.r, self.phi, names)(p)  # r, φ and their derivatives
        _check_finite(raw, names, p)
        if not (raw[0] > 0).all():
            k = int(np.argmax(raw[0] <= 0))
            rule = f"must be > 0; it is {raw[0][k]:.3g} at p = {p[k]:.6g}"
            raise InvalidInputError(names[0], rule)
        self._check(names)


@dataclass(frozen=True)
class TablePath(_Curve):
    """A path through points (x_k, y_k) (m), k = 0 … n − 1, n ≥ 4, in this order.

    The points are joined by a cubic spline in the chord-length parameter p (the distance
    along the polygon through the points, scaled to [0, 1]) with SciPy's not-a-knot end
    conditions. Why: the spline is C², so the tangent, β and β' are continuous, which the
    root finding of Remark 1 needs; chord length, unlike p = k/(n − 1), keeps |dz/dp|
    nearly constant for unevenly spaced points (no overshoot, loops or cusps); not-a-knot
    assumes nothing at the ends (a natural spline would force zero curvature there, a
    clamped one needs end tangents the table does not have; a periodic one closes the
    path). Beyond the table the spline is not used (p stays in [0, 1]).
    """

    x: tuple[float, ...]
    y: tuple[float, ...]
    key: str = field(default="path", compare=False, repr=False)

    @classmethod
    def from_points(cls, points, key: str = "path") -> TablePath:
        """From an (n, 2) array of points."""
        pts = np.asarray(points, dtype=float)
        if pts.ndim != 2 or pts.shape[1] != 2:
            raise InvalidInputError(key, "must be an (n, 2) array of points (x, y)", pts.shape)
        return cls(tuple(pts[:, 0]), tuple(pts[:, 1]), key)

    def __post_init__(self) -> None:
        names = (f"{self.key}.x", f"{self.key}.y")
        columns = [_column(names[0], self.x), _column(names[1], self.y)]
        n = len(columns[0])
        if len(columns[1]) != n:
            raise InvalidInputError(
                names[1], f"must have as many values as {names[0]} ({n})", len(columns[1])
            )
        if n < MIN_POINTS:
            raise InvalidInputError(
                self.key, f"needs at least {MIN_POINTS} points for a smooth path", n
            )
        pts = np.column_stack(columns)
        chord = np.hypot(*np.diff(pts, axis=0).T)
        if not (chord > 0).all():
            k = int(np.argmin(chord > 0))
            raise InvalidInputError(self.key, f"points {k} and {k + 1} coincide", tuple(pts[k]))
        knots = np.concatenate(([0.0], np.cumsum(chord) / chord.sum()))
        knots[-1] = 1.0
        spline = CubicSpline(knots, pts, bc_type="not-a-knot")
        setattr_ = object.__setattr__
        setattr_(self, "x", tuple(columns[0].tolist()))
        setattr_(self, "y", tuple(columns[1].tolist()))
        setattr_(self, "_spline", spline)
        setattr_(self, "_knots", spline.x.tolist())
        setattr_(self, "_pieces", [tuple(spline.c[:, i, :].ravel()) for i in range(n - 1)])
        self._check(names)

    @property
    def breakpoints(self) -> tuple[float, ...]:
        """The interior knots (the third derivative jumps there)."""
        return tuple(self._knots[1:-1])

    def evaluate(self, p):
        p = np.asarray(p, dtype=float)
        v, d, dd = self._spline(p), self._spline(p, 1), self._spline(p, 2)
        return v[..., 0], v[..., 1], d[..., 0], d[..., 1], dd[..., 0], dd[..., 1]

    def evaluate_scalar(self, p: float):
        i = min(max(bisect.bisect_right(self._knots, p) - 1, 0), len(self._pieces) - 1)
        h = p - self._knots[i]
        a3, b3, a2, b2, a1, b1, a0, b0 = self._pieces[i]  # x, y coefficients of h³ … h⁰
        return (
            ((a3 * h + a2) * h + a1) * h + a0,
            ((b3 * h + b2) * h + b1) * h + b0,
            (3 * a3 * h + 2 * a2) * h + a1,
            (3 * b3 * h + 2 * b2) * h + b1,
            6 * a3 * h + 2 * a2,
            6 * b3 * h + 2 * b2,
        )


class SensorView:
    """A path seen from the sensor: ρ, φ (unwrapped), β (unwrapped) and their rates.

    Building it checks that the path starts, ends and stays off the sensor
    (`InvalidInputError` naming the path's key), then refines a grid of p until φ and β
    change by at most `MAX_STEP` between nodes (ρ too); unwrapped values at any p are the
    principal values shifted by 2πk to the grid's nearest interpolant.
    """

    def __init__(self, path: GivenPath, sensor: tuple[float, float]) -> None:
        self.path = path
        self.sensor = sensor
        self._s = complex(*sensor)
        self._check_clearance()
        self._build_grid()
        z = self._relative(np.array([0.0, 1.0]))[0]
        self.rho_a, self.rho_b = np.log(np.abs(z)).tolist()
        self.phi_a, self.phi_b = float(self.phi_grid[0]), float(self.phi_grid[-1])
        self.d_rho, self.d_phi = self.rho_b - self.rho_a, self.phi_b - self.phi_a

    # -- evaluation -------------------------------------------------------------------

    def _relative(self, p):
        """z − s, z', z'' (complex arrays)."""
        x, y, dx, dy, ddx, ddy = self.path.evaluate(p)
        return (x + 1j * y) - self._s, dx + 1j * dy, ddx + 1j * ddy

    def relative_scalar(self, p: float) -> tuple[complex, complex]:
        """(z − s, z') at one p, fast (Python floats)."""
        x, y, dx, dy, _, _ = self.path.evaluate_scalar(p)
        return complex(x, y) - self._s, complex(dx, dy)

    def _unwrap(self, p, principal, grid_values):
        ref = np.interp(p, self.grid, grid_values)
        return principal + 2 * np.pi * np.round((ref - principal) / (2 * np.pi))

    def polar(self, p):
        """(ρ, φ): ln r and the polar angle unwrapped continuously from φ_A ∈ (−π, π]."""
        p = np.asarray(p, dtype=float)
        z = self._relative(p)[0]
        return np.log(np.abs(z)), self._unwrap(p, np.angle(z), self.phi_grid)

    def phi_scalar(self, p: float, z: complex) -> float:
        """φ at p given z − s there (fast)."""
        g = self.grid_list
        i = min(max(bisect.bisect_right(g, p) - 1, 0), len(g) - 2)
        a, b = self.phi_list[i], self.phi_list[i + 1]
        ref = a + (b - a) * (p - g[i]) / (g[i + 1] - g[i])
        principal = cmath.phase(z)
        return principal + 2 * math.pi * round((ref - principal) / (2 * math.pi))

    def log_tangent(self, p):
        """(ρ', φ') = (Re, Im) of w' = z'/(z − s)."""
        z, dz, _ = self._relative(np.asarray(p, dtype=float))
        w = dz / z
        return w.real, w.imag

    def beta(self, p):
        """β = atan2(φ', ρ') unwrapped along the path (rad)."""
        p = np.asarray(p, dtype=float)
        z, dz, _ = self._relative(p)
        return self._unwrap(p, np.angle(dz / z), self.beta_grid)

    def beta_rate(self, p):
        """dβ/dp = Im(z''/z' − z'/(z − s))."""
        z, dz, ddz = self._relative(np.asarray(p, dtype=float))
        return (ddz / dz - dz / z).imag

    def samples(self, n: int = 400) -> dict[str, np.ndarray]:
        """p, x, y, ρ, φ, β at `n` equally spaced p."""
        p = np.linspace(0.0, 1.0, n)
        x, y = self.path.position(p)
        rho, phi = self.polar(p)
        return {"p": p, "x": x, "y": y, "rho": rho, "phi": phi, "beta": self.beta(p)}

    # -- construction -----------------------------------------------------------------

    def _check_clearance(self) -> None:
        p = np.linspace(0.0, 1.0, CHECK_SAMPLES)
        r = np.abs(self._relative(p)[0])
        floor = SENSOR_CLEARANCE * float(r.max())
        key = self.path.key
        where = f"the sensor at ({self.sensor[0]:g}, {self.sensor[1]:g})"
        if not r[0] > floor:
            raise InvalidInputError(key, f"starts at {where}: it must start elsewhere")
        if not r[-1] > floor:
            raise InvalidInputError(key, f"ends at {where}: it must end elsewhere")

        def distance(q: float) -> float:
            return abs(self.relative_scalar(q)[0])

        for i in _local_minima(r, REFINE_BELOW * float(r.max())):
            q, value = _refine_minimum(distance, p, i)
            if not value > floor:
                raise InvalidInputError(
                    key, f"passes through {where} at p ≈ {q:.6g}: it must keep off it (r > 0)"
                )

    def _build_grid(self) -> None:
        p = np.linspace(0.0, 1.0, 1025)
        while True:
            z, dz, ddz = self._relative(p)
            w = dz / z
            d_phi = np.angle(z[1:] / z[:-1])
            d_beta = np.angle(w[1:] / w[:-1])
            d_rho = np.diff(np.log(np.abs(z)))
            h = np.diff(p)
            rate = np.maximum(np.abs(w), np.abs((ddz / dz - w).imag))  # |w'| ≥ |ρ'|, |φ'|
            step = np.maximum(rate[1:], rate[:-1]) * h
            bad = np.maximum.reduce([np.abs(d_phi), np.abs(d_beta), np.abs(d_rho), step]) > MAX_STEP
            if not bad.any():
                break
            if p.size + bad.sum() > MAX_NODES:
                raise InvalidInputError(
                    self.path.key,
                    "turns too fast about the sensor (passes too close to it) to be resolved",
                )
            p = np.sort(np.concatenate((p, 0.5 * (p[:-1][bad] + p[1:][bad]))))
        self.grid = p
        self.phi_grid = np.angle(z[0]) + np.concatenate(([0.0], np.cumsum(d_phi)))
        self.beta_grid = np.angle(w[0]) + np.concatenate(([0.0], np.cumsum(d_beta)))
        self.beta_rate_grid = (ddz / dz - w).imag
        self.grid_list, self.phi_list = p.tolist(), self.phi_grid.tolist()

    # -- the extremes of β (Corollary 1) ------------------------------------------------

    def beta_critical_points(self) -> np.ndarray:
        """The interior p where β' = 0 (β's local extremes), by root finding.

        Candidates are the sign changes of β' between grid nodes, and pairs of sign
        changes hidden between nodes next to a local minimum of |β'| (found by bounded
        minimisation of ±β' there). Where β' vanishes to rounding (|β'| ≤ 1e-10 of its
        scale, e.g. on a logarithmic spiral) β is constant and needs no refinement.
        """
        if "_critical" in self.__dict__:
            return self._critical
        p, f = self.grid, self.beta_rate_grid
        scale = max(float(np.abs(f).max()), 1.0)
        tiny = 1e-10 * scale
        sign = np.where(np.abs(f) <= tiny, 0.0, np.sign(f))

        def rate(q: float) -> float:
            return float(self.beta_rate(np.array([q]))[0])

        roots = []
        for i in np.flatnonzero(sign[:-1] * sign[1:] < 0):
            roots.append(brentq(rate, p[i], p[i + 1], xtol=1e-15))
        for i in np.flatnonzero((sign[1:-1] == 0) & (sign[:-2] * sign[2:] < 0)) + 1:
            roots.append(brentq(rate, p[i - 1], p[i + 1], xtol=1e-15))
        for i in _local_minima(np.abs(f), REFINE_BELOW * scale):
            if sign[i] == 0 or (i > 0 and sign[i - 1] != sign[i]):
                continue
            if i + 1 < p.size and sign[i + 1] != sign[i]:
                continue
            q, value = _refine_minimum(lambda s, c=sign[i]: c * rate(s), p, i)
            if value < -tiny:
                lo, hi = p[max(i - 1, 0)], p[min(i + 1, p.size - 1)]
                for a, b in ((lo, q), (q, hi)):
                    if rate(a) * rate(b) < 0:
                        roots.append(brentq(rate, a, b, xtol=1e-15))
        self._critical = np.unique(np.clip(roots, 0.0, 1.0))
        return self._critical

    def beta_range(self) -> tuple[float, float]:
        """(β_min, β_max) on the path (rad): over the ends, the grid and β's extremes."""
        candidates = np.concatenate((self.beta_grid, self.beta(self.beta_critical_points())))
        return float(candidates.min()), float(candidates.max())


def sensor_xy(sensor) -> tuple[float, float]:
    """(x, y) of a sensor given as a pair or as an object with x and y."""
    if hasattr(sensor, "x") and hasattr(sensor, "y"):
        sensor = (sensor.x, sensor.y)
    try:
        x, y = (float(v) for v in sensor)
    except (TypeError, ValueError):
        raise InvalidInputError("sensor", "must be a point (x, y)", sensor) from None
    if not (math.isfinite(x) and math.isfinite(y)):
        raise InvalidInputError("sensor", "must have finite coordinates", sensor)
    return x, y


def _column(key: str, values: Sequence[float]) -> np.ndarray:
    try:
        column = np.asarray(values, dtype=float)
    except (TypeError, ValueError):
        raise InvalidInputError(key, "must be a list of numbers", values) from None
    if column.ndim != 1:
        raise InvalidInputError(key, "must be a list of numbers", values)
    bad = ~np.isfinite(column)
    if bad.any():
        k = int(np.argmax(bad))
        raise InvalidInputError(key, f"value {k} is not a finite number", float(column[k]))
    return column


def _check_finite(values, names: tuple[str, str], p: np.ndarray) -> None:
    """(x, y, x', y', x'', y'') must be finite at every sample p."""
    for k, v in enumerate(values):
        bad = ~np.isfinite(v)
        if bad.any():
            what = ("is", "has a derivative that is", "has a second derivative that is")[k // 2]
            raise InvalidInputError(names[k % 2], f"{what} not finite at p = {p[bad][0]:.6g}")


def _local_minima(values: np.ndarray, below: float) -> np.ndarray:
    """Indices of the samples that are below `below` and not larger than their
    neighbours (ends included): the candidates worth a local refinement."""
    v = np.asarray(values)
    left = np.concatenate(([True], v[1:] <= v[:-1]))
    right = np.concatenate((v[:-1] <= v[1:], [True]))
    return np.flatnonzero(left & right & (v < below))


def _refine_minimum(function, p: np.ndarray, i: int):
    """(p, value) of the minimum of `function` between the neighbours of sample i."""
    lo, hi = p[max(i - 1, 0)], p[min(i + 1, p.size - 1)]
    out = minimize_scalar(function, bounds=(lo, hi), method="bounded", options={"xatol": 1e-14})
    q, value = float(out.x), float(out.fun)
    at_node = function(float(p[i]))
    if at_node < value:
        q, value = float(p[i]), at_node
    return q, value
