"""A wind forecast on a latitude–longitude grid, as a wind on the sphere (MODELS.md §4).

Weather services give the wind as arrays: eastward u and northward v at the nodes of a
latitude–longitude grid, at a few valid times. `Forecast` makes them a field of the
sphere-wind protocol (`models.wind_sphere`: angles in radians, u east and v north in m/s,
gradients per radian), interpolated as the planar `wind_grid.Grid` is, and for the same
reason: the steering law needs the wind's gradient, and an integrator needs it
continuous. So each time slice gets an interpolating bicubic spline in (latitude,
longitude) degrees (`RectBivariateSpline`, kx = ky = 3, s = 0), whose derivatives, times
180/π, are the gradient per radian; between time slices the interpolation is linear.

The grid
    Latitudes may come in either order (north to south, as in GRIB files, is common);
    rows at ±90° are fine. Longitudes may be given from 0 to 360 or from −180 to 180; a
    column repeated a full turn apart (0 and 360, −180 and 180) is kept once. The grid is
    **global** when its columns go round the circle, no step between neighbouring
    longitudes (the step across the seam included) exceeding 1.5 times the median
    step: the spline is then built on the columns padded with 16 more on each side,
    taken round the circle, so that values and gradients pass smoothly across 0°/360°
    and ±180° (the seam matches to about 10⁻⁹ of the wind's size). Otherwise the grid is
    **regional**, the columns on either side of its widest gap being its edges.

Beyond the edges
    A forecast covers part of the sphere (a regional grid; a global one whose rows stop
    short of the poles) and part of the time (t_first to t_last, s since the flight's
    start). Beyond its edges it holds the values at the nearest edge, and beyond its
    first and last times the values of those times, so that an integrator may step a
    little past an edge; the gradient is that of the held field (zero across the edge it
    holds). `contains(lat, lon)` and `time_range` tell the solver where the forecast
    ends, and the solvers refuse a route that leaves it (`solvers.shooting
    .zermelo_geometry`).

Missing values are refused, not filled: a NaN in u or v (a masked region, say) raises
`InvalidInputError` with their count.

Reading GRIB and NetCDF files is `flightopt.io.wind_forecast` (file I/O stays out of the
physics layer).
"""

from __future__ import annotations

import bisect
import math
from typing import ClassVar

import numpy as np
from scipy.interpolate import RectBivariateSpline

from ..errors import InvalidInputError
from . import _backend as B
from .wind_grid import MIN_POINTS

PAD = 16
"""Columns added on each side of a global grid, taken round the circle: the spline's end
conditions then reach the seam damped by about 0.27 per column (10⁻⁹ after 16)."""

GLOBAL_STEP_RATIO = 1.5
"""A grid is global when no longitude step round the circle exceeds this × the median."""

_TOLERANCE = 1e-9
"""Degrees: two longitudes this close are one column; `contains` allows this much."""

_DEG = 180.0 / math.pi
"""Degrees per radian: the factor from the spline's derivative per degree to per radian."""


def _g(value: float) -> str:
    return f"{value:.6g}"


def _vector(values, key: str, what: str) -> np.ndarray:
    """A finite 1-D float array."""
    try:
        array = np.array(values, dtype=float)
    except (TypeError, ValueError):
        raise InvalidInputError(key, f"{what} must be an array of numbers") from None
    if array.ndim != 1:
        raise InvalidInputError(key, f"{what} must be a 1-D array, got shape {array.shape}")
    if not np.all(np.isfinite(array)):
        raise InvalidInputError(key, f"{what} must not contain NaN or infinity")
    return array


def _coordinate(values, key: str, what: str, low: float, high: float) -> np.ndarray:
    array = _vector(values, key, what)
    if array.size < MIN_POINTS:
        raise InvalidInputError(
            key,
            f"{what} need at least {MIN_POINTS} points for bicubic interpolation, got {array.size}",
        )
    outside = (array < low - _TOLERANCE) | (array > high + _TOLERANCE)
    if outside.any():
        bad = float(array[np.argmax(outside)])
        raise InvalidInputError(key, f"{what} must lie in [{_g(low)}, {_g(high)}]°", bad)
    return np.clip(array, low, high)


def _samples(values, key: str, name: str, shape, axes) -> np.ndarray:
    """A finite float array of `shape`; missing values are counted and the first located."""
    try:
        array = np.array(values, dtype=float)
    except (TypeError, ValueError):
        raise InvalidInputError(key, f"{name} must be an array of numbers") from None
    if array.shape != shape:
        dims = "(time, lat, lon)" if len(shape) == 3 else "(lat, lon)"
        raise InvalidInputError(
            key,
            f"{name} must have shape {dims} = {shape} to match the coordinates, got {array.shape}",
        )
    bad = ~np.isfinite(array)
    if bad.any():
        index = np.unravel_index(int(np.argmax(bad)), shape)
        where = ", ".join(
            f"{label} = {_g(axis[i])}{unit}"
            for (label, axis, unit), i in zip(axes, index, strict=True)
        )
        count, nan = int(bad.sum()), int(np.isnan(array).sum())
        values = "value" if count == 1 else "values"
        kind = "(NaN)" if nan == count else "(NaN) or infinite"
        raise InvalidInputError(
            key,
            f"{name} has {count} missing {values} {kind} among its {array.size} points, the "
            f"first at {where}; flightopt does not fill gaps in a forecast: crop the grid "
            "to where the wind is known, or fill it beforehand",
        )
    return array


def _longitudes(lon: np.ndarray, u: np.ndarray, v: np.ndarray, key: str):
    """(longitudes, column order, global?) with the longitudes increasing and contiguous.

    A global grid starts at 0° (given 0–360) or at the first column from −180° (given
    −180–180); a regional one starts after its widest gap, in the convention given where
    it fits there, else in the other one.
    """
    wrapped = np.mod(lon, 360.0)
    wrapped[wrapped >= 360.0] -= 360.0
    order = np.argsort(wrapped, kind="stable")
    keep = [int(order[0])]
    for a in order[1:].tolist():
        b = keep[-1]
        if wrapped[a] - wrapped[b] > _TOLERANCE:
            keep.append(a)
            continue
        for name, field in (("u", u), ("v", v)):  # one meridian twice: the same values?
            if not np.array_equal(field[..., a], field[..., b]):
                raise InvalidInputError(
                    f"{key}.lon",
                    f"longitudes {_g(lon[b])}° and {_g(lon[a])}° are the same meridian, but "
                    f"{name} differs between them",
                )
    if wrapped[keep[0]] + 360.0 - wrapped[keep[-1]] <= _TOLERANCE:  # e.g. 0 and 359.9999999999
        keep.pop()
    columns = np.array(keep)
    values = wrapped[columns]
    if values.size < MIN_POINTS:
        raise InvalidInputError(
            f"{key}.lon",
            f"longitudes need at least {MIN_POINTS} distinct meridians for bicubic "
            f"interpolation, got {values.size}",
        )
    gaps = np.diff(np.append(values, values[0] + 360.0))
    negative = bool((lon < 0).any())
    is_global = bool(gaps.max() <= GLOBAL_STEP_RATIO * np.median(gaps))
    if is_global:
        start = int(np.searchsorted(values, 180.0)) % values.size if negative else 0
    else:
        start = (int(np.argmax(gaps)) + 1) % values.size
    turns = np.arange(values.size) < start
    columns = np.roll(columns, -start)
    values = np.roll(values + 360.0 * turns, -start)
    if values[-1] > 360.0 or (negative and values[0] >= 180.0):
        values = values - 360.0
    return values, columns, is_global


def _cubic(knots, i: int, x: float):
    """The four cubic B-splines nonzero on knot span i at x, and their derivatives
    (de Boor–Cox, unrolled: this is the hot path of a float evaluation)."""
    l1, l2, l3 = x - knots[i], x - knots[i - 1], x - knots[i - 2]
    r1, r2, r3 = knots[i + 1] - x, knots[i + 2] - x, knots[i + 3] - x
    # degree 1
    t = 1.0 / (r1 + l1)
    n0, n1 = r1 * t, l1 * t
    # degree 2
    t = n0 / (r1 + l2)
    m0, saved = r1 * t, l2 * t
    t = n1 / (r2 + l1)
    m1, m2 = saved + r2 * t, l1 * t
    # degree 3, and the derivative from the degree-2 splines
    d0 = m0 / (r1 + l3)
    d1 = m1 / (r2 + l2)
    d2 = m2 / (r3 + l1)
    return (
        r1 * d0,
        l3 * d0 + r2 * d1,
        l2 * d1 + r3 * d2,
        l1 * d2,
        -3.0 * d0,
        3.0 * (d0 - d1),
        3.0 * (d1 - d2),
        3.0 * d2,
    )


class Forecast:
    """Wind (u east, v north, m/s) on a latitude–longitude grid, as a wind on the sphere.

    Parameters
    ----------
    latitudes, longitudes : array_like
        The grid's rows and columns, degrees, at least 4 each: latitudes in [−90, 90] in
        either order, longitudes in [0, 360] or [−180, 180] (see the module's docstring
        for global and regional grids).
    u, v : array_like
        Shape (lat, lon), or (time, lat, lon) with `times`: u[k, j, i] is the wind at
        (latitudes[j], longitudes[i]) at times[k]. No NaN.
    times : array_like, optional
        Strictly increasing, at least 2, s since the flight's start (negative for a
        valid time before it); None for a wind at one time, held for the whole flight.
    key : str
        The scenario key that errors name (`key`.lat, `key`.lon, `key`.time, `key`.u,
        `key`.v).

    Attributes
    ----------
    latitudes, longitudes : ndarray
        As used: latitudes increasing, longitudes increasing and contiguous (a regional
        grid across the seam of the convention given runs in the other one).
    u, v : ndarray
        The samples, reordered to match.
    times : ndarray or None
    is_global : bool
        Whether the longitudes go round the circle.
    time_dependent : bool
    time_range : (float, float) or None
        (t_first, t_last), s; None for a wind at one time.

    `velocity`, `gradient` and `velocity_and_gradient` take floats (floats out, the fast
    path for an ODE right-hand side) or NumPy arrays (broadcast, arrays out); latitude and
    longitude in radians. CasADi symbols are not accepted.
    """

    on_sphere: ClassVar[bool] = True  # a wind on the sphere (models.wind_sphere)

    def __init__(self, latitudes, longitudes, u, v, times=None, *, key: str = "wind") -> None:
        self.key = key
        lat = _coordinate(latitudes, f"{key}.lat", "latitudes", -90.0, 90.0)
        lon = _coordinate(longitudes, f"{key}.lon", "longitudes", -180.0, 360.0)
        if times is None:
            self.times = None
        else:
            self.times = _vector(times, f"{key}.time", "times")
            if self.times.size < 2:
                raise InvalidInputError(
                    f"{key}.time",
                    f"times need at least 2 points to interpolate, got {self.times.size}; "
                    "give times=None for a wind at one time",
                )
            steps = np.diff(self.times)
            if np.any(steps <= 0):
                i = int(np.argmax(steps <= 0)) + 1
                raise InvalidInputError(
                    f"{key}.time",
                    f"times must be strictly increasing; element {i} = "
                    f"{_g(self.times[i])} follows {_g(self.times[i - 1])}",
                )
        shape: tuple[int, ...] = (lat.size, lon.size)
        axes = [("lat", lat, "°"), ("lon", lon, "°")]
        if self.times is not None:
            shape = (self.times.size, *shape)
            axes.insert(0, ("t", self.times, " s"))
        u = _samples(u, f"{key}.u", "u", shape, axes)
        v = _samples(v, f"{key}.v", "v", shape, axes)

        rows = np.argsort(lat, kind="stable")
        lat = lat[rows]
        if np.any(np.diff(lat) <= 0):
            i = int(np.argmax(np.diff(lat) <= 0))
            raise InvalidInputError(f"{key}.lat", "latitudes must be distinct", float(lat[i]))
        u, v = u[..., rows, :], v[..., rows, :]
        lon, columns, self.is_global = _longitudes(lon, u, v, key)
        u, v = u[..., columns], v[..., columns]
        for array in (lat, lon, u, v, *(() if self.times is None else (self.times,))):
            array.flags.writeable = False
        self.latitudes, self.longitudes, self.u, self.v = lat, lon, u, v
        self.time_dependent = self.times is not None
        self.time_range = (
            None if self.times is None else (float(self.times[0]), float(self.times[-1]))
        )

        # Python floats for the float path (compared on every call).
        self._lat0, self._lat1 = float(lat[0]), float(lat[-1])
        self._lon0, self._lon1 = float(lon[0]), float(lon[-1])
        gap = 360.0 - (self._lon1 - self._lon0)
        self._cut = self._lon0 - gap / 2  # λ is taken into [cut, cut + 360)
        self._time_list = None if self.times is None else self.times.tolist()

        n = lon.size
        if self.is_global:
            index = np.arange(-PAD, n + PAD)
            columns = np.mod(index, n)
            knots_lon = lon[columns] + 360.0 * np.floor_divide(index, n)
        else:
            columns, knots_lon = np.arange(n), lon
        slices = zip(u.reshape(-1, lat.size, n), v.reshape(-1, lat.size, n), strict=True)
        self._splines = [
            tuple(RectBivariateSpline(lat, knots_lon, s[:, columns], kx=3, ky=3, s=0) for s in pair)
            for pair in slices
        ]
        tx, ty, _ = self._splines[0][0].tck
        shape_c = (tx.size - 4, ty.size - 4)
        # coefficients[k][component][row][column]: the float path sums 4 × 4 of them
        self._coefficients = np.array(
            [[np.reshape(s.tck[2], shape_c) for s in pair] for pair in self._splines]
        )
        self._tx, self._ty = tx.tolist(), ty.tolist()
        self._ix, self._iy = tx.size - 5, ty.size - 5  # the last knot spans
        self._blocks: dict[tuple[int, int, int], tuple[list[float], list[float] | None]] = {}
        """(time slice, lat span, lon span) → the 2 × 4 × 4 coefficients of u and v there
        as a flat list, and their change to the next slice: filled as the float path
        meets the cells (a route crosses a few dozen), so that it slices no arrays."""

    def _block(self, k: int, i: int, j: int) -> tuple[list[float], list[float] | None]:
        key = (k, i, j)
        found = self._blocks.get(key)
        if found is None:
            rows, cols = slice(i - 3, i + 1), slice(j - 3, j + 1)
            here = self._coefficients[k, :, rows, cols]
            if k + 1 < len(self._coefficients):
                step = (self._coefficients[k + 1, :, rows, cols] - here).ravel().tolist()
                found = (here.ravel().tolist(), step)
            else:
                found = (here.ravel().tolist(), None)
            self._blocks[key] = found
        return found

    def __reduce__(self):
        """Pickle the samples, not the splines (rebuilt on loading; for multiprocessing)."""
        return (_rebuild, (self.latitudes, self.longitudes, self.u, self.v, self.times, self.key))

    def __repr__(self) -> str:
        extent = "global" if self.is_global else f"[{_g(self._lon0)}, {_g(self._lon1)}]°"
        times = ""
        if self.time_range is not None and self.times is not None:
            t0, t1 = self.time_range
            times = f", {self.times.size} times, t ∈ [{_g(t0)}, {_g(t1)}] s"
        return (
            f"Forecast({self.latitudes.size}×{self.longitudes.size} points, lat ∈ "
            f"[{_g(self._lat0)}, {_g(self._lat1)}]°, lon {extent}{times})"
        )

    # -- where the forecast is known ----------------------------------------------------

    def contains(self, lat, lon):
        """Whether (lat, lon), radians, lies on the grid (closed bounds); arrays broadcast.
        Times are `time_range`'s business."""
        if isinstance(lat, float | int) and isinstance(lon, float | int):
            phi = lat * _DEG
            if not self._lat0 - _TOLERANCE <= phi <= self._lat1 + _TOLERANCE:
                return False
            if self.is_global:
                return True
            lam = self._cut + (lon * _DEG - self._cut) % 360.0
            return self._lon0 - _TOLERANCE <= lam <= self._lon1 + _TOLERANCE
        phi = np.degrees(np.asarray(lat, dtype=float))
        lam = self._cut + np.mod(np.degrees(np.asarray(lon, dtype=float)) - self._cut, 360.0)
        inside = (self._lat0 - _TOLERANCE <= phi) & (phi <= self._lat1 + _TOLERANCE)
        if not self.is_global:
            inside = inside & (self._lon0 - _TOLERANCE <= lam) & (lam <= self._lon1 + _TOLERANCE)
        return np.broadcast_to(inside, np.broadcast_shapes(phi.shape, lam.shape)).copy()

    # -- evaluation ---------------------------------------------------------------------

    def velocity(self, lat, lon, t=0.0):
        """(u, v), m/s: eastward, northward."""
        return self.velocity_and_gradient(lat, lon, t)[:2]

    def gradient(self, lat, lon, t=0.0):
        """(∂u/∂φ, ∂u/∂λ, ∂v/∂φ, ∂v/∂λ), m/s per radian, from the spline's derivatives."""
        return self.velocity_and_gradient(lat, lon, t)[2:]

    def velocity_and_gradient(self, lat, lon, t=0.0):
        """(u, v, ∂u/∂φ, ∂u/∂λ, ∂v/∂φ, ∂v/∂λ) in one call."""
        if (
            isinstance(lat, float | int)
            and isinstance(lon, float | int)
            and isinstance(t, float | int)
        ):
            return self._point(float(lat), float(lon), float(t))
        if B._is_casadi(lat, lon, t):
            raise NotImplementedError("a wind Forecast cannot be evaluated on CasADi symbols")
        return self._points(lat, lon, t)

    def _point(self, lat: float, lon: float, t: float):
        """The float path: knot spans by bisection and the 4 × 4 B-spline sums by hand."""
        phi, g_lat = lat * _DEG, _DEG
        if phi < self._lat0:
            phi, g_lat = self._lat0, 0.0
        elif phi > self._lat1:
            phi, g_lat = self._lat1, 0.0
        lam, g_lon = self._cut + (lon * _DEG - self._cut) % 360.0, _DEG
        if not self.is_global:
            if lam < self._lon0:
                lam, g_lon = self._lon0, 0.0
            elif lam > self._lon1:
                lam, g_lon = self._lon1, 0.0
        tx, ty = self._tx, self._ty
        i = min(max(bisect.bisect_right(tx, phi) - 1, 3), self._ix)
        j = min(max(bisect.bisect_right(ty, lam) - 1, 3), self._iy)
        a0, a1, a2, a3, da0, da1, da2, da3 = _cubic(tx, i, phi)
        b0, b1, b2, b3, db0, db1, db2, db3 = _cubic(ty, j, lam)
        times = self._time_list
        if times is None or t <= times[0]:
            c = self._block(0, i, j)[0]
        elif t >= times[-1]:
            c = self._block(len(times) - 1, i, j)[0]
        else:  # linear in time: the two slices' coefficients blended, then one sum
            k = bisect.bisect_right(times, t) - 1
            w = (t - times[k]) / (times[k + 1] - times[k])
            here, step = self._block(k, i, j)
            c = [x + w * y for x, y in zip(here, step or (), strict=True)]
        out = []
        for o in (0, 16):  # u, then v; r_ab: row (latitude) a, column (longitude) b
            r00, r01, r02, r03, r10, r11, r12, r13 = c[o : o + 8]
            r20, r21, r22, r23, r30, r31, r32, r33 = c[o + 8 : o + 16]
            # along the latitude: the value and its derivative, for each of the 4 columns
            s0 = a0 * r00 + a1 * r10 + a2 * r20 + a3 * r30
            s1 = a0 * r01 + a1 * r11 + a2 * r21 + a3 * r31
            s2 = a0 * r02 + a1 * r12 + a2 * r22 + a3 * r32
            s3 = a0 * r03 + a1 * r13 + a2 * r23 + a3 * r33
            e0 = da0 * r00 + da1 * r10 + da2 * r20 + da3 * r30
            e1 = da0 * r01 + da1 * r11 + da2 * r21 + da3 * r31
            e2 = da0 * r02 + da1 * r12 + da2 * r22 + da3 * r32
            e3 = da0 * r03 + da1 * r13 + da2 * r23 + da3 * r33
            out.append(b0 * s0 + b1 * s1 + b2 * s2 + b3 * s3)
            out.append(g_lat * (b0 * e0 + b1 * e1 + b2 * e2 + b3 * e3))
            out.append(g_lon * (db0 * s0 + db1 * s1 + db2 * s2 + db3 * s3))
        (u, u_lat, u_lon), (v, v_lat, v_lon) = out[:3], out[3:]
        return u, v, u_lat, u_lon, v_lat, v_lon

    def _points(self, lat, lon, t):
        """The array path: SciPy's spline evaluation, slice by slice."""
        lat, lon, t = np.broadcast_arrays(*(np.asarray(a, dtype=float) for a in (lat, lon, t)))
        shape = lat.shape
        phi = np.degrees(lat.ravel())
        lam = self._cut + np.mod(np.degrees(lon.ravel()) - self._cut, 360.0)
        g_lat = np.where((phi < self._lat0) | (phi > self._lat1), 0.0, _DEG)
        phi = np.clip(phi, self._lat0, self._lat1)
        if self.is_global:
            g_lon = np.full(phi.shape, _DEG)
        else:
            g_lon = np.where((lam < self._lon0) | (lam > self._lon1), 0.0, _DEG)
            lam = np.clip(lam, self._lon0, self._lon1)
        if self.times is None:
            left, weight = np.zeros(phi.shape, dtype=int), np.zeros(phi.shape)
        else:
            ts = np.clip(t.ravel(), self.times[0], self.times[-1])
            left = np.clip(
                np.searchsorted(self.times, ts, side="right") - 1, 0, self.times.size - 2
            )
            weight = (ts - self.times[left]) / (self.times[left + 1] - self.times[left])
        results = [np.zeros(phi.shape) for _ in range(6)]
        orders = ((0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1), (1, 1, 0), (1, 0, 1))
        for k in np.unique(left).tolist():
            at = left == k
            w = weight[at]
            for result, (c, d_lat, d_lon) in zip(results, orders, strict=True):
                value = self._splines[k][c].ev(phi[at], lam[at], dx=d_lat, dy=d_lon)
                if self.times is not None:
                    later = self._splines[k + 1][c].ev(phi[at], lam[at], dx=d_lat, dy=d_lon)
                    value = (1 - w) * value + w * later
                result[at] = value
        results[2] *= g_lat
        results[4] *= g_lat
        results[3] *= g_lon
        results[5] *= g_lon
        return tuple(result.reshape(shape) for result in results)

    # -- construction from fields -------------------------------------------------------

    @classmethod
    def from_field(cls, field, latitudes, longitudes, times=None, *, key: str = "wind"):
        """Sample a sphere wind (with a `velocity` that takes NumPy arrays, radians) at the
        nodes (degrees); for tests against the analytic field and for example files."""
        lat = _vector(latitudes, f"{key}.lat", "latitudes")
        lon = _vector(longitudes, f"{key}.lon", "longitudes")
        PHI, LAM = np.meshgrid(np.radians(lat), np.radians(lon), indexing="ij")

        def sample(t: float):
            u, v = field.velocity(PHI, LAM, t)
            return np.broadcast_to(u, PHI.shape), np.broadcast_to(v, PHI.shape)

        if times is None:
            u, v = sample(0.0)
        else:
            times = _vector(times, f"{key}.time", "times")
            u, v = (np.stack(c) for c in zip(*(sample(float(t)) for t in times), strict=True))
        return cls(lat, lon, u, v, times, key=key)


def _rebuild(latitudes, longitudes, u, v, times, key):
    return Forecast(latitudes, longitudes, u, v, times, key=key)
