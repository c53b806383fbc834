"""Isochrones of a Zermelo problem: the fronts of the extremal field at regular times.

From the start, extremals set out in every initial heading and obey the steering law
(`zermelo_geometry`: the plane's (x, y, β), the sphere's unit position and heading
(s, d)). At a time t their end points form the front of the field; it moves outwards
with the wind, and the minimum-time path reaches the target on the front of its final
time T. Drawn at t_k = k·T/count, the fronts show why the route goes where it goes.

A front is the image of the circle of initial headings: it is ordered by heading and
closed (the last heading neighbours the first). Past a caustic (where neighbouring
extremals cross) a front folds into swallowtails, points reached by extremals that are
no longer the fastest; the outer envelope is the reachable set's boundary.

How: all headings fly at once, as arrays, by DOP853 (the tableau of `dop853`; each
extremal keeps its own time and step size, and each step is clipped to end on the
extremal's next t_k, so no dense output is needed). One extremal at a time through
`dop853.integrate`, as the fan flies, is the same method but costs a Python call of the
right-hand side per extremal and stage: ~9 s for the gridded vortex
(`examples/zermelo_vortex_grid.toml`, ~140 µs a spline evaluation) against ~0.3 s as
arrays, and ~0.5 s against ~0.05–0.1 s for the analytic winds. The right-hand sides are
the array forms of the fan's (tests/test_zermelo_isochrones.py holds them equal at
random states): on the plane the steering law of `zermelo_flight` through the
geometry's wind (a grid's clamped to its box), on the sphere `zermelo_sphere_flight`'s.
An extremal stops, and its later points are NaN, where one of the geometry's terminal
events fires (it left a gridded wind; it outlasted a forecast) or where its state is no
longer finite.

Refinement: where neighbouring points of a front lie further apart than SPREAD × what
still air gives (2π V t_k / headings), headings are added in the gap (as many as it is
too wide, at most 8 a round), for at most MAX_ROUNDS rounds and MAX_FACTOR × headings
extremals in all, never closer than 1/FINEST of the first sampling's step.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from types import MappingProxyType

import numpy as np

from ...errors import FlightoptError
from ...models.wind import fused_evaluation
from .dop853_tableau import E3, E5, N_STAGES, A, B, C
from .zermelo_geometry import SphereGeometry, geometry

RTOL = 1e-6
"""Relative (and absolute) tolerance of the flights: far below a picture's resolution
(1e-8 takes 2.5× the steps in a gridded wind, whose spline knots DOP853 steps through
with rejections)."""
SPREAD = 2.0
"""A gap of a front is refined where it exceeds SPREAD × the still-air spacing."""
MAX_FACTOR = 4
"""At most MAX_FACTOR × `headings` extremals are flown."""
MAX_ROUNDS = 3
"""Rounds of refinement at most (each flies the new headings together)."""
FINEST = 64
"""Headings are never closer than 1/FINEST of the first sampling's step."""
MAX_STEPS = 1000
MIN_STEP = 1e-6
"""An extremal stops after MAX_STEPS steps or when its step falls below MIN_STEP × the
time flown to (one drawn into a point vortex would shrink its steps without end and
hold up every other)."""
SAFETY, MIN_FACTOR, MAX_GROWTH, EXPONENT = 0.9, 0.2, 10.0, -1.0 / 8.0
"""DOP853's step-size control (as in `dop853`)."""


@dataclass(frozen=True, eq=False)
class Fronts:
    """The fronts of the extremal field at `times`.

    Attributes
    ----------
    times : ndarray, shape (count,)
        t_k = k·T/count, k = 1 … count, s (the last is T).
    headings : ndarray, shape (n,)
        The initial headings flown, rad in [0, 2π), increasing (the fan's angle: β from
        +x on the plane; ψ from north, clockwise, on the sphere).
    coordinates : mapping of name to ndarray, shape (count, n)
        The fronts' points: ``x``, ``y`` (m) on the plane, ``lat``, ``lon`` (deg, lon in
        (−180, 180]) on the sphere; row k is the front at times[k], column j the
        extremal from headings[j]; NaN where that extremal stopped before the time.
    """

    times: np.ndarray
    headings: np.ndarray
    coordinates: Mapping[str, np.ndarray]

    @property
    def names(self) -> tuple[str, ...]:
        """The coordinates' names: ("x", "y") or ("lat", "lon")."""
        return tuple(self.coordinates)

    def __getitem__(self, name: str) -> np.ndarray:
        return self.coordinates[name]

    def front(self, k: int) -> dict[str, np.ndarray]:
        """The front at times[k] as named arrays, ordered by initial heading."""
        return {name: values[k] for name, values in self.coordinates.items()}


def fronts(problem, final_time: float, count: int = 8, headings: int = 180) -> Fronts:
    """The fronts at t_k = k·`final_time`/`count` of the extremals from `problem`'s
    start (a `Zermelo` or a `ZermeloSphere`), from `headings` initial headings evenly
    around the circle, refined where a front's points lie far apart (module docstring).

    Raises ValueError for a `final_time` that is not positive and finite, `count` < 1 or
    `headings` < 8."""
    T = float(final_time)
    if not (math.isfinite(T) and T > 0):
        raise ValueError(f"final_time must be positive and finite, got {final_time!r}")
    if count < 1 or headings < 8:
        raise ValueError(f"need count ≥ 1 and headings ≥ 8, got {count} and {headings}")
    shape = geometry(problem)
    times = T * np.arange(1, count + 1) / count
    times[-1] = T
    rhs = _array_rhs(shape)
    stops = [e for e in shape.events[1:] if getattr(e, "terminal", False)]
    # where an extremal is, in m, to measure a front's gaps: R s on the sphere, (x, y)
    dims, scale = (3, shape.radius) if isinstance(shape, SphereGeometry) else (2, 1.0)

    step = 2 * math.pi / headings
    angles = step * np.arange(headings)
    states = _fly(rhs, stops, np.array([shape.initial(a) for a in angles]).T, times)
    limit = SPREAD * problem.airspeed * times * step  # the widest gap of each front, m
    for _ in range(MAX_ROUNDS):
        budget = MAX_FACTOR * headings - angles.size
        new = _refinements(angles, states[:dims] * scale, limit, step / FINEST, budget)
        if new.size == 0:
            break
        more = _fly(rhs, stops, np.array([shape.initial(a) for a in new]).T, times)
        angles = np.concatenate([angles, new])
        states = np.concatenate([states, more], axis=-1)
        order = np.argsort(angles, kind="stable")
        angles, states = angles[order], states[..., order]

    with np.errstate(all="ignore"):  # NaN states, or a point exactly at a pole
        path, _ = shape.trajectory(times, states)
    coordinates = {name: np.array(values, dtype=float) for name, values in path.items()}
    for values in (*coordinates.values(), times, angles):
        values.setflags(write=False)
    return Fronts(times, angles, MappingProxyType(coordinates))


def _refinements(angles, points, limit, finest: float, budget: int) -> np.ndarray:
    """The headings to add: in each gap (between a heading and the next, cyclically)
    where some front's points lie more than `limit` apart, as many as the gap is too
    wide (1 to 8), widest gaps first, `budget` in all."""
    if budget <= 0:
        return np.empty(0)
    gaps = np.linalg.norm(points - np.roll(points, -1, axis=-1), axis=0) / limit[:, None]
    worst = np.where(np.isfinite(gaps), gaps, 0.0).max(axis=0)
    width = np.append(angles[1:], angles[0] + 2 * math.pi) - angles
    wanted = (worst > 1.0) & (width > 1.5 * finest)
    if not wanted.any():
        return np.empty(0)
    split = np.clip(np.ceil(np.maximum(worst, 2.0)), 2, 9).astype(int)  # parts per gap
    split = np.minimum(split, np.maximum(2, (width / finest).astype(int)))
    out = []
    for i in np.flatnonzero(wanted)[np.argsort(-worst[wanted], kind="stable")].tolist():
        parts = int(split[i])
        out += [angles[i] + width[i] * j / parts for j in range(1, parts)]
        if len(out) >= budget:
            break
    return np.mod(np.array(out[:budget]), 2 * math.pi)


def _fly(rhs, stops, y0: np.ndarray, times: np.ndarray) -> np.ndarray:
    """The states (n_state, count, m) at `times` of the m extremals from the columns of
    `y0`, NaN after an extremal stops (module docstring).

    The columns fly together, each with its own time and step size (one step size for
    all would be set by whichever extremal is worst off at the moment: in a gridded
    wind, whichever crosses a spline knot, some 650 steps instead of ~40); each step is
    clipped to end on the column's next t_k."""
    n, m = y0.shape
    out = np.full((n, times.size, m), np.nan)
    columns = np.arange(m)  # the columns still flying
    t, y = np.zeros(m), y0.astype(float)
    h = np.full(m, times[-1] / 1000)
    k = np.zeros(m, dtype=int)  # each column's next time
    steps = np.zeros(m, dtype=int)
    rejected = np.zeros(m, dtype=bool)
    K = np.empty((N_STAGES + 1, n, m))
    with np.errstate(all="ignore"):  # extremals that fail become NaN and are dropped
        try:
            f = rhs(t, y)
            g = [_event_values(e, t, y, f) for e in stops]
            while columns.size:
                target = times[k]
                clipped = t + h >= target
                step = np.where(clipped, target - t, h)
                y_new, f_new, error = _step(rhs, t, step, y, f, K[:, :, : columns.size])
                accept = error < 1.0
                factor = SAFETY * error**EXPONENT
                grow = np.where(error == 0, MAX_GROWTH, np.minimum(MAX_GROWTH, factor))
                grow = np.where(rejected, np.minimum(grow, 1.0), grow)
                h = np.where(
                    accept,
                    np.maximum(step * grow, np.where(clipped, h, 0.0)),
                    step * np.maximum(MIN_FACTOR, factor),
                )
                rejected = ~accept
                t = np.where(accept, np.where(clipped, target, t + step), t)
                y[:, accept], f[:, accept] = y_new[:, accept], f_new[:, accept]
                steps += 1
                stopped = ~np.isfinite(error) | (h < MIN_STEP * times[-1]) | (steps > MAX_STEPS)
                for i, e in enumerate(stops):
                    after = g[i].copy()
                    after[accept] = _event_values(e, t[accept], y[:, accept], f[:, accept])
                    stopped |= accept & _crossed(getattr(e, "direction", 0), g[i], after)
                    g[i] = after
                reached = accept & clipped & ~stopped
                out[:, k[reached], columns[reached]] = y[:, reached]
                k[reached] += 1
                keep = ~stopped & (k < times.size)
                columns, t, y, f, h, k, steps = (
                    columns[keep],
                    t[keep],
                    y[:, keep],
                    f[:, keep],
                    h[keep],
                    k[keep],
                    steps[keep],
                )
                rejected, g = rejected[keep], [v[keep] for v in g]
        except FlightoptError:  # the wind refuses a time or place: what flew so far stays
            pass
    return out


def _step(rhs, t, h, y, f, K):
    """One DOP853 step of every column (its own t and h): the new states, their
    derivatives and each column's error norm (SciPy's `_estimate_error_norm`)."""
    K[0] = f
    for s in range(1, N_STAGES):
        K[s] = rhs(t + C[s] * h, y + h * np.tensordot(A[s, :s], K[:s], axes=1))
    y_new = y + h * np.tensordot(B, K[:N_STAGES], axes=1)
    f_new = rhs(t + h, y_new)
    K[N_STAGES] = f_new
    scale = RTOL + np.maximum(np.abs(y), np.abs(y_new)) * RTOL
    e5 = np.sum((np.tensordot(E5, K, axes=1) / scale) ** 2, axis=0)
    e3 = np.sum((np.tensordot(E3, K, axes=1) / scale) ** 2, axis=0)
    denominator = e5 + 0.01 * e3
    norm = np.where(denominator > 0, np.abs(h) * e5 / np.sqrt(denominator * y.shape[0]), 0.0)
    return y_new, f_new, norm


def _event_values(event, t, y, f) -> np.ndarray:
    """A geometry event g(t, state, derivative) (on floats) for each column."""
    rows = zip(t.tolist(), y.T.tolist(), f.T.tolist(), strict=True)
    return np.array([float(event(tj, yj, fj)) for tj, yj, fj in rows])


def _crossed(direction: float, before, after) -> np.ndarray:
    """Whether a terminal event fired between two values (in its direction)."""
    rising, falling = (before < 0) & (after >= 0), (before > 0) & (after <= 0)
    if direction > 0:
        return rising
    return falling if direction < 0 else rising | falling


def _array_rhs(shape) -> Callable:
    """The extremals' right-hand side on arrays (one column an extremal)."""
    if isinstance(shape, SphereGeometry):
        return _sphere_rhs(shape.problem)
    V, wind = shape.problem.airspeed, fused_evaluation(shape.problem.wind)  # a grid's clamped

    def plane(t, y):  # `zermelo_flight.extremal_rhs`: the wind's six values from one call
        u, v, ux, uy, vx, vy = wind(y[0], y[1], t)
        s, c = np.sin(y[2]), np.cos(y[2])
        return np.array([V * c + u, V * s + v, vx * s * s + (ux - vy) * s * c - uy * c * c])

    return plane


def _sphere_rhs(problem):
    """`zermelo_sphere_flight.extremal_rhs` on arrays: state (s, d), six rows."""
    V, R = problem.airspeed, problem.radius
    wind = fused_evaluation(problem.wind)

    def rhs(t, y):
        sx, sy, sz, dx, dy, dz = y
        c = np.hypot(sx, sy)
        pole = c == 0
        safe = np.where(pole, 1.0, c)
        lat, lon = np.arctan2(sz, c), np.arctan2(sy, sx)
        u, v, u_lat, u_lon, v_lat, v_lon = (
            np.broadcast_to(np.asarray(a, dtype=float), c.shape) for a in wind(lat, lon, t)
        )
        # east and north (at a pole: east along +y, north = s × east)
        ex, ey = np.where(pole, 0.0, -sy / safe), np.where(pole, 1.0, sx / safe)
        nx, ny = np.where(pole, -sz, -sz * sx / safe), np.where(pole, 0.0, -sz * sy / safe)
        nz = c
        wx, wy, wz = u * ex + v * nx, u * ey + v * ny, v * nz
        vx, vy, vz = (V * dx + wx) / R, (V * dy + wy) / R, (V * dz + wz) / R
        mx, my, mz = sy * dz - sz * dy, sz * dx - sx * dz, sx * dy - sy * dx
        d_e, d_n = dx * ex + dy * ey, dx * nx + dy * ny + dz * nz
        m_e, m_n = mx * ex + my * ey, mx * nx + my * ny + mz * nz
        tan_lat = np.where(pole, 0.0, sz / safe)
        dmu = (m_e * u_lon / safe + m_n * u_lat) / R
        dmv = (m_e * v_lon / safe + m_n * v_lat) / R
        omega = -(d_e * dmu + d_n * dmv + (u * d_n - v * d_e) * m_e * tan_lat / R)
        along = dx * vx + dy * vy + dz * vz
        return np.array(
            [
                vx,
                vy,
                vz,
                -along * sx + omega * mx,
                -along * sy + omega * my,
                -along * sz + omega * mz,
            ]
        )

    return rhs
