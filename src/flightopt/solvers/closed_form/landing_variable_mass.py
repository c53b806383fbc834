"""Soft landing, variable mass, no atmosphere (seed 001 §4.1, seed 002 §4.1.2).

During the burn m = m0 − α(t − t*) and v = v* − k ln(m/m0) − g(t − t*) (seed 001
eq. 4.9). Write L = ln(m0/m(T)) for the logarithmic mass ratio of the burn. The burn that
ends at rest on the ground starts from a state whose specific energy e = v²/2 + g y is

    e_s(L) = k² φ(L),   φ(L) = L²/2 − c (1 − (1 + L) e^{−L}),   c = g m0 / (α k),

(c is the initial weight-to-thrust ratio). The free fall keeps e0 = V²/2 + gH, so the
switch solves φ(L) = e0/k². φ'(L) = L (1 − c e^{−L}) and φ is convex where it increases
(L > L1 = max(0, ln c)), and negative on (0, L1]: the root is unique and Newton's method
started above it (at an explicit upper bound, see `log_mass_ratio`) descends to it
monotonically. No starting guess is needed and no spurious root can be found — the
seeds instead eliminated t* with eq. (4.11) and searched T with the secant method from
a hand-picked interval.
"""

from __future__ import annotations

import numpy as np

from . import _landing_codes as codes

MAX_NEWTON_STEPS = 60
"""Newton from L0 needs about 6–12 steps; the cap only guards against NaN input."""


def _phi(L, c):
    """φ(L) and φ'(L); 1 − (1 + L)e^{−L} is written with expm1 to keep small L exact."""
    e = np.exp(-L)
    psi = -np.expm1(-L) - L * e
    return 0.5 * L * L - c * psi, L * (1.0 - c * e)


def log_mass_ratio(q, c):
    """The root L > max(0, ln c) of φ(L) = q (q = e0/k² > 0), elementwise.

    Start from an upper bound of the root, so that Newton descends monotonically:
    φ(L) ≥ L²/2 − c gives sqrt(2(q + c)); since 1 − (1 + L)e^{−L} ≤ L²/2, also
    φ(L) ≥ (1 − c)L²/2, which gives the tighter sqrt(2q/(1 − c)) when c < 1.
    """
    with np.errstate(divide="ignore", invalid="ignore"):
        tight = np.where(c < 1, np.sqrt(2.0 * q / (1.0 - c)), np.inf)
    L = np.minimum(np.sqrt(2.0 * (q + c)), tight)
    for _ in range(MAX_NEWTON_STEPS):
        f, df = _phi(L, c)
        step = (f - q) / df
        L_next = L - step
        # Convexity makes the iterates fall monotonically; stop when they no longer do.
        done = ~(L_next < L)
        L = np.where(done, L, L_next)
        if np.all(done | (np.abs(step) <= 4e-16 * L)):
            break
    return L


def switch_and_landing(H, V, g, m0, k, alpha):
    """t*, T (s), final mass (kg) and outcome code, elementwise over broadcast arrays
    (altitude H, velocity V, gravity g, initial mass m0, exhaust speed k, mass flow α).
    The code ignores the dry mass; the caller compares the propellant with it."""
    H, V, g, m0, k, alpha = np.broadcast_arrays(*map(np.asarray, (H, V, g, m0, k, alpha)))
    e0 = 0.5 * V * V + g * H
    c = g * m0 / (alpha * k)
    with np.errstate(invalid="ignore", divide="ignore"):
        L = log_mass_ratio(e0 / (k * k), c)
        burn = (m0 / alpha) * -np.expm1(-L)
        v_switch = g * burn - k * L
        t_switch = (V - v_switch) / g
        t_final = t_switch + burn
        m_final = m0 * np.exp(-L)
    code = np.full(H.shape, codes.OK, dtype=np.int8)
    code[t_switch < 0] = codes.BELOW_STOPPING_CURVE
    code[(H == 0) & (V == 0)] = codes.AT_REST_ON_GROUND
    return t_switch, t_final, m_final, code
