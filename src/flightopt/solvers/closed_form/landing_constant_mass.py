"""Soft landing, constant mass, no atmosphere: exact solution (seed 001 §4.2, seed 002 §4.1.1).

Both phases have constant acceleration: −g in free fall, B = a_T − g during the burn
(a_T = αk/m0). In the (altitude, velocity) plane the free fall keeps the specific energy
e0 = V²/2 + gH, and the burn that ends at rest on the ground passes through y = v²/(2B).
Their intersection is explicit:

    y* = e0 / a_T,   v* = −sqrt(2 e0 B / a_T),   t* = (V − v*)/g,   T = t* + |v*|/B,

which is the positive root of the seeds' quadratic (seed 002 eq. 4.9; seed 001 eq. 4.19
with the corrected constant c10 = αk/(2m0)·(t*)² + y0, see MODELS.md §2 erratum).
"""

from __future__ import annotations

import numpy as np

from . import _landing_codes as codes


def switch_and_landing(H, V, g, a_thrust):
    """t*, T (s) and outcome code for arrays of altitude H, velocity V, gravity g and
    thrust acceleration a_T = αk/m0 (all broadcast together)."""
    H, V, g, a_thrust = np.broadcast_arrays(*map(np.asarray, (H, V, g, a_thrust)))
    with np.errstate(invalid="ignore", divide="ignore"):
        brake = a_thrust - g
        e0 = 0.5 * V * V + g * H
        v_switch = -np.sqrt(2.0 * e0 * brake / a_thrust)
        t_switch = (V - v_switch) / g
        t_final = t_switch - v_switch / brake
    code = np.full(H.shape, codes.OK, dtype=np.int8)
    code[t_switch < 0] = codes.BELOW_STOPPING_CURVE
    code[brake <= 0] = codes.LOW_THRUST
    code[(H == 0) & (V == 0)] = codes.AT_REST_ON_GROUND
    return t_switch, t_final, code


def impact_speed_immediate_burn(H, V, g, a_thrust):
    """Speed (m/s) at the ground when the burn starts at t = 0 from below the stopping
    curve: v² = V² − 2BH."""
    return np.sqrt(np.maximum(V * V - 2.0 * (a_thrust - g) * H, 0.0))
