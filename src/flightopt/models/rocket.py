"""The Meshchersky variable-mass point mass (MODELS.md §1; seed 001 ch. 2–3, seed 002 ch. 3).

Notation: `u` = −dm/dt ∈ [0, α] is the mass flow (kg/s), `k` the relative exhaust speed
(m/s), so the thrust is u·k (N); `m` the current mass (kg), `g` gravity (m/s²), `D` the
drag force vector (N). The y axis points up.

- 1-D: m ÿ = u k − m g + D_y, ṁ = −u
- 2-D: m ẍ = u k cos φ + D_x, m ÿ = u k sin φ − m g + D_y (φ from +x)
- 3-D: thrust along (cos φ sin θ, sin φ, cos φ cos θ) (φ elevation above the x–z plane,
  θ azimuth from +z; the direction MODELS.md fixes where both seeds print typos).

Drag here is a force with its sign (see `flightopt.models.drag`). All functions are pure
and accept NumPy arrays or CasADi symbols.
"""

from __future__ import annotations

from . import _backend as B


def thrust(u, k):
    """Thrust magnitude F = u·k (N)."""
    return u * k


def thrust_direction_2d(phi):
    """Unit thrust vector (x, y) for the angle φ measured from +x towards +y."""
    return B.cos(phi), B.sin(phi)


def thrust_direction_3d(phi, theta):
    """Unit thrust vector (x, y, z), y up: φ elevation above the horizontal x–z plane,
    θ azimuth from +z towards +x."""
    return B.cos(phi) * B.sin(theta), B.sin(phi), B.cos(phi) * B.cos(theta)


def acceleration_1d(m, u, k, g, drag=0.0):
    """Vertical acceleration ÿ = (u k + D_y)/m − g."""
    return (thrust(u, k) + drag) / m - g


def acceleration_2d(m, u, k, phi, g, drag=(0.0, 0.0)):
    """(ẍ, ÿ) of the planar point mass."""
    ex, ey = thrust_direction_2d(phi)
    f = thrust(u, k)
    return (f * ex + drag[0]) / m, (f * ey + drag[1]) / m - g


def acceleration_3d(m, u, k, phi, theta, g, drag=(0.0, 0.0, 0.0)):
    """(ẍ, ÿ, z̈) of the spatial point mass, y up."""
    ex, ey, ez = thrust_direction_3d(phi, theta)
    f = thrust(u, k)
    return (f * ex + drag[0]) / m, (f * ey + drag[1]) / m - g, (f * ez + drag[2]) / m


def mass_rate(u):
    """ṁ = −u."""
    return -u
