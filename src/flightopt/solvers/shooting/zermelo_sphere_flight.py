"""Flying a Zermelo extremal on the sphere, in Cartesian form (no singularity at a pole).

The state is the unit position s and the unit heading d (tangent to the sphere at s),
six floats. With the local east and north unit vectors e, n at s, the wind is
w = u e + v n (m/s), and with m = s × d (d turned 90° anticlockwise, seen from outside):

    ṡ = (V d + w)/R
    ḋ = −(d·ṡ) s + ω m,        ω = −d·∇_m w

The first term of ḋ carries d along by parallel transport (a great circle in still air);
ω is the plane's steering law β̇ = −d·(∂w/∂m) (seed 000 eq. 21, written with the heading
and its normal) with the derivative covariant:

    d·∇_m w = d_E D_m u + d_N D_m v + (u d_N − v d_E) m_E tan φ / R,
    D_m f = m_E f_λ/(R cos φ) + m_N f_φ/R.

In latitude and longitude this is the steering law in `problems.zermelo_sphere`
(tests/test_zermelo_sphere.py checks the two against each other at random states).
Only the wind's (u, v) and their derivatives per radian are singular at a pole (the
directions east and north are); the still air and the solid-body rotation are not.
"""

from __future__ import annotations

import math

from ...models.wind import fused_evaluation


def extremal_rhs(problem):
    """fun(t, sx, sy, sz, dx, dy, dz) → the six derivatives along an extremal."""
    V, R = problem.airspeed, problem.radius
    wind = fused_evaluation(problem.wind)
    sqrt, atan2 = math.sqrt, math.atan2

    def rhs(t, sx, sy, sz, dx, dy, dz):
        c = sqrt(sx * sx + sy * sy)
        lat, lon = atan2(sz, c), atan2(sy, sx)
        u, v, u_lat, u_lon, v_lat, v_lon = wind(lat, lon, t)
        if c > 0:  # east and north
            ex, ey = -sy / c, sx / c
            nx, ny = -sz * sx / c, -sz * sy / c
        else:  # at a pole any east will do (n = s × e): the wind there is a limit anyway
            ex, ey = 0.0, 1.0
            nx, ny = -sz, 0.0
        nz = c
        # the wind and the velocity
        wx, wy, wz = u * ex + v * nx, u * ey + v * ny, v * nz
        vx, vy, vz = (V * dx + wx) / R, (V * dy + wy) / R, (V * dz + wz) / R
        # the heading's normal m = s × d and the components in (e, n)
        mx, my, mz = sy * dz - sz * dy, sz * dx - sx * dz, sx * dy - sy * dx
        d_e, d_n = dx * ex + dy * ey, dx * nx + dy * ny + dz * nz
        m_e, m_n = mx * ex + my * ey, mx * nx + my * ny + mz * nz
        tan_lat = sz / c if c > 0 else 0.0
        cos_lat = c if c > 0 else 1.0
        dmu = (m_e * u_lon / cos_lat + m_n * u_lat) / R
        dmv = (m_e * v_lon / cos_lat + m_n * v_lat) / R
        omega = -(d_e * dmu + d_n * dmv + (u * d_n - v * d_e) * m_e * tan_lat / R)
        along = dx * vx + dy * vy + dz * vz
        return (
            vx,
            vy,
            vz,
            -along * sx + omega * mx,
            -along * sy + omega * my,
            -along * sz + omega * mz,
        )

    return rhs


def basis(sx, sy, sz):
    """(east, north) unit vectors at the unit position s (NumPy arrays or floats)."""
    import numpy as np

    c = np.hypot(sx, sy)
    ex, ey = -sy / c, sx / c
    return (ex, ey, 0.0 * c), (-sz * sx / c, -sz * sy / c, c)


def heading(sx, sy, sz, dx, dy, dz):
    """ψ, rad: the heading d from north, clockwise (east is π/2)."""
    import numpy as np

    (ex, ey, _), (nx, ny, nz) = basis(sx, sy, sz)
    return np.arctan2(dx * ex + dy * ey, dx * nx + dy * ny + dz * nz)
