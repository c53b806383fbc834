"""What the evasion figures draw besides the path: every winding's spiral and F(z)."""

from __future__ import annotations

import contextlib
import math

import numpy as np


def spirals(problem, samples: int = 400) -> list[tuple[dict, np.ndarray, np.ndarray]]:
    """(candidate, x, y) of the logarithmic spiral from A to B of every winding of the
    constant-speed problem (seed 003, Fig. 6); [] for the other modes."""
    from ..solvers.closed_form import evasion_speed

    if problem.mode != "constant-speed":
        return []
    sx, sy = problem.sensor.x, problem.sensor.y
    xa, ya = problem.start.x - sx, problem.start.y - sy
    xb, yb = problem.target.x - sx, problem.target.y - sy
    rho_a, phi_a = math.log(math.hypot(xa, ya)), math.atan2(ya, xa)
    rho_b = math.log(math.hypot(xb, yb))
    s = np.linspace(0.0, 1.0, samples)
    out = []
    for c in evasion_speed.candidates(problem):
        rho = rho_a + s * (rho_b - rho_a)
        phi = phi_a + s * (c["target_angle"] - phi_a)
        out.append((c, sx + np.exp(rho) * np.cos(phi), sy + np.exp(rho) * np.sin(phi)))
    return out


def f_curve(result, problem, samples: int = 600):
    """(z_deg, F, root_deg, F_at_root) of Lemma 3's F(z) on (−90°, 90°) for the
    constant-speed general case (seed 003, Fig. 8); None when the answer has no z."""
    from ..solvers.closed_form import evasion_general, evasion_speed

    if problem.mode != "constant-speed" or result.quantities.get("z_deg") is None:
        return None
    g = evasion_speed.geometry(problem)
    dphi = g.mirror * (result["target_angle"] - g.phi_a)
    frame = evasion_general.Frame(g.nu_c, g.r_a, g.r_b, dphi, g.T)
    root = result["z_deg"]
    try:
        at_root = float(evasion_general.F_value(frame, math.radians(root)))
    except (ValueError, ZeroDivisionError, ArithmeticError):
        return None  # a special case (ν = 0, a circle) is not decided by F's root
    z = np.linspace(-0.5 * np.pi + 1e-6, 0.5 * np.pi - 1e-6, samples)
    values = np.full(z.shape, np.nan)
    for i, zz in enumerate(z):
        # F has poles: leave a gap in the curve there.
        with contextlib.suppress(ValueError, ZeroDivisionError, ArithmeticError):
            values[i] = float(evasion_general.F_value(frame, float(zz)))
    return np.degrees(z), values, root, at_root


def constant_speed_law(result) -> tuple[np.ndarray, np.ndarray] | None:
    """(t, speed) of the speed law: the sampled control, or the constant V0 over [0, T]."""
    traj = result.trajectory
    if traj is None:
        return None
    if "speed" in traj.controls:
        return traj.t, traj["speed"]
    if result.quantities.get("speed") is not None:
        return np.array([traj.t[0], traj.t[-1]]), np.array([result["speed"]] * 2)
    return None
