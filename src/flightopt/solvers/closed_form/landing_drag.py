"""Soft landing, constant mass, drag R·v² against the motion (seed 001 §4.3, seed 002 §4.1.3).

The seeds integrate each phase in time (tanh in free fall, tan during the burn; seed 001
eqs. 4.21–4.25, seed 002 eqs. 4.24–4.33) and solve the two resulting equations for
(t*, T) numerically. Here the phases are joined in the (altitude, speed²) plane instead,
where both are linear ODEs: while descending, w = v² obeys dw/dy = 2(a − g + ξ² w)
(ξ² = R/m0, a the thrust acceleration). Hence

- free fall from (H, V), V ≤ 0:  w_f(y) = v_t² + (V² − v_t²) e^{2ξ²(y − H)},  v_t² = g/ξ²
- burn ending at rest on the ground:  w_b(y) = (B/ξ²)(e^{2ξ² y} − 1),  B = a_T − g,

and their intersection is explicit: e^{2ξ² y*} = a_T / (B + (g − ξ²V²) e^{−2ξ²H}).
The times follow from the seeds' tanh/tan laws:

- burn:       T − t* = atan(ξ|v*|/√B) / (ξ√B)
- free fall:  atanh(ξ|v|/√g) / (ξ√g) between |V| and |v*| (acoth above the terminal speed),
  evaluated in a form that stays exact near the terminal speed (see `_fall_time`)
- a rising start (V > 0) first coasts to its apex, drag and gravity both pulling down:
  after atan(ξV/√g)/(ξ√g), at H + ln(1 + ξ²V²/g)/(2ξ²).

No root finding at all, so no starting guess and no spurious root. expm1/log1p keep the
formulas exact as R → 0, where they tend to the no-drag solution.
"""

from __future__ import annotations

import numpy as np

from . import _landing_codes as codes


def _coast_to_apex(H, V, g, xi):
    """Altitude and time of the apex for a rising start (V > 0); identity otherwise."""
    rising = V > 0
    rg = np.sqrt(g)
    t_apex = np.where(rising, np.arctan(xi * V / rg) / (xi * rg), 0.0)
    h_apex = np.where(rising, H + np.log1p(xi * xi * V * V / g) / (2 * xi * xi), H)
    return h_apex, np.where(rising, 0.0, V), t_apex


def _fall_time(speed_from, speed_to, H_from, y_to, g, xi):
    """Time of a drag-limited fall from (H_from, speed_from) to (y_to, speed_to).

    With x = ξ|v|/√g the time is [atanh x]/(ξ√g) below the terminal speed and
    [acoth x]/(ξ√g) above it. Near the terminal speed both lose every digit to
    cancellation in 1 − x, so use the free-fall law 1 − x² ∝ e^{2ξ²y} (exact along the
    fall): atanh x_to − atanh x_from = ln((1 + x_to)/(1 + x_from)) + ξ²(H_from − y_to),
    and the same for acoth. One formula, exact on both sides and at the terminal speed.
    """
    rg = np.sqrt(g)
    x_from, x_to = xi * speed_from / rg, xi * speed_to / rg
    gain = np.log1p((x_to - x_from) / (1 + x_from))
    return (gain + xi * xi * (H_from - y_to)) / (xi * rg)


def switch_and_landing(H, V, g, a_thrust, xi):
    """t*, T (s) and outcome code, elementwise; ξ = sqrt(R/m0) > 0 (1/m)."""
    H, V, g, a_thrust, xi = np.broadcast_arrays(*map(np.asarray, (H, V, g, a_thrust, xi)))
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        brake = a_thrust - g
        x2 = xi * xi
        H0, V0, t0 = _coast_to_apex(H, V, g, xi)
        decay = np.exp(-2 * x2 * H0)
        # Above the burn curve at t = 0 (w_b(H0) ≥ V0²) is the condition for t* ≥ 0.
        below = V0 * V0 > (brake / x2) * np.expm1(2 * x2 * H0)
        den = brake + (g - x2 * V0 * V0) * decay
        num = -g * np.expm1(-2 * x2 * H0) + x2 * V0 * V0 * decay
        y_switch = np.log1p(num / den) / (2 * x2)
        speed_switch = np.sqrt((brake / x2) * np.expm1(2 * x2 * y_switch))
        burn = np.arctan(xi * speed_switch / np.sqrt(brake)) / (xi * np.sqrt(brake))
        t_switch = t0 + _fall_time(-V0, speed_switch, H0, y_switch, g, xi)
        t_final = t_switch + burn
    code = np.full(H.shape, codes.OK, dtype=np.int8)
    code[below] = codes.BELOW_STOPPING_CURVE
    code[brake <= 0] = codes.LOW_THRUST
    code[(H == 0) & (V == 0)] = codes.AT_REST_ON_GROUND
    return t_switch, t_final, code


def impact_speed_immediate_burn(H, V, g, a_thrust, xi):
    """Ground speed (m/s) when burning from t = 0 below the stopping curve (V < 0):
    w(0) = −B/ξ² + (V² + B/ξ²) e^{−2ξ²H}."""
    brake, x2 = a_thrust - g, xi * xi
    w = V * V * np.exp(-2 * x2 * H) + (brake / x2) * np.expm1(-2 * x2 * H)
    return np.sqrt(np.maximum(w, 0.0))
