"""Gravitational acceleration as a function of altitude (MODELS.md §1).

`h` is the altitude above the surface (m), `g0` the surface value (m/s²).
"""

from __future__ import annotations


def constant(h, g0):
    """Uniform gravity: g(h) = g0 (the seeds' flat-earth model)."""
    return g0 + 0 * h


def inverse_square(h, g0, radius):
    """Newtonian gravity of a spherical body of the given `radius` (m):
    g(h) = g0 · (radius / (radius + h))²."""
    ratio = radius / (radius + h)
    return g0 * ratio * ratio
