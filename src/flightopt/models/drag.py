"""Drag laws (MODELS.md §1).

The seeds' drag magnitude is D(v, h) = c · v² · e^{−β h} (seed 001 eq. 3.1, with the
coefficient c and the density decay β; β = 0 gives the R·v² law of the soft-landing
variants). Drag opposes the motion. Two ways to apply it in 2-D/3-D:

- vector (physical, the default): F = −D(|v|, h) · v/|v| = −c e^{−βh} |v| v
- per-component (the seeds' form): F_i = −c e^{−βh} |v_i| v_i

All functions take NumPy arrays or CasADi symbols.
"""

from __future__ import annotations

from . import _backend as B


def magnitude(speed, h, c, beta=0.0):
    """D(v, h) = c · v² · e^{−β h}, N (c in kg/m, β in 1/m, h in m)."""
    return c * speed * speed * B.exp(-beta * h)


def force_1d(v, h, c, beta=0.0):
    """Drag along one axis, against the motion: −c e^{−βh} |v| v."""
    return -c * B.exp(-beta * h) * B.fabs(v) * v


def force_vector(velocity, h, c, beta=0.0):
    """Drag vector against the velocity (tuple of components): −c e^{−βh} |v| v."""
    speed = B.hypot(*velocity)
    scale = -c * B.exp(-beta * h) * speed
    return tuple(scale * vi for vi in velocity)


def force_per_component(velocity, h, c, beta=0.0):
    """The seeds' per-component drag: F_i = −c e^{−βh} |v_i| v_i."""
    return tuple(force_1d(vi, h, c, beta) for vi in velocity)
