"""Maximum range by the closed form: the seed's three-variable NLP solved exactly.

Seed 002 §4.2 integrates the burn and the coast (eqs. 4.41–4.50), states the NLP in
(t0, tk, α) and stops ("solve with GAMS"). Here it is solved. Notation: m0, k (the
seed's u), K, m_k, g as in `flightopt.problems.max_range`; b = t0 the burn time,
c = cos α, s = sin α, z = K b/m0 the burnt fraction of the initial mass.

Burn (seed eqs. 4.41–4.44, written with L = ln(m0/m) = −log1p(−z) and its integral
Λ(b) = ∫₀ᵇ L dt = b − (m(b)/K) L = (m0/K)[z + (1 − z) log1p(−z)]):

    vx = k c L,   vy = k s L − g b,   x = k c Λ,   y = k s Λ − g b²/2.

Coast (eqs. 4.47–4.50): a parabola. y(tk) = 0 gives the coast time in closed form,
τ = tk − b = (vy + w)/g with w = sqrt(vy² + 2 g y) the vertical impact speed, and

    R(b, α) = x(tk) = x + vx τ.

Burning all propellant is optimal: differentiating R with τ given implicitly by
y(tk) = 0,

    ∂R/∂b = τ (a_x + vx a_y / w) > 0,   a = (K k/m(b)) (c, s) the thrust acceleration,

for every α ∈ [0, π/2) and τ > 0, so R grows with b up to the propellant limit:
t0 = (m0 − m_k)/K (`sensitivity_to_burn_time`; tested against finite differences).

The angle: ∂R/∂α = k (Λ + L τ)(−s + c vx / w) ∝ S(α) = k L c² − s w, so the optimum has
tan α = vx / w: the thrust is perpendicular to the impact velocity (vx, −w) — the
transversality condition of the minimum principle, whose costates λ_v ∝ (tk − t)·const
make the optimal angle constant (Theorem 9 of the seed). With w² = s (k² s L² − 2 g k D),
D = (m0/K) L − b ≥ 0, the term s w grows and k L c² falls with α, so S is strictly
decreasing on [α_min, π/2]: its root is unique and bisection finds it to the last bit
(vectorised over arrays). α_min = arcsin(m0 g/(K k)) is the ground constraint (the
rocket must lift off at once, see the problem's docstring); if S(α_min) ≤ 0 the optimum
lies on it, and then an angle that varies in time can do better than any constant one.

Impulsive limit (K → ∞): Λ, D → 0, w = k s L and S ∝ c² − s², so α → 45° and
R → (k L)²/g = v²/g, the ballistic range of the ideal speed.
"""

from __future__ import annotations

import math
import time

import numpy as np

from ...problems.max_range import MaxRange
from ...result import Result, Status, Trajectory

METHOD = "closed-form"
MAX_BISECTIONS = 200
"""The bracket [α_min, π/2] halves to one ulp in about 60 steps; the cap guards NaN."""
SAMPLES_PER_PHASE = 200


def _arrays(*xs):
    return (a.astype(float) for a in np.broadcast_arrays(*map(np.asarray, xs)))


def burnout(burn_time, angle, mass, exhaust_velocity, max_mass_flow, gravity):
    """State at the end of a burn of `burn_time` s at `angle` rad (seed eqs. 4.41–4.44):
    dict x, y, vx, vy, m, L = ln(m0/m), Lam = ∫L dt; elementwise over broadcast arrays."""
    b, a, m0, k, K, g = _arrays(burn_time, angle, mass, exhaust_velocity, max_mass_flow, gravity)
    z = K * b / m0
    log1p = np.log1p(-z)
    L = -log1p
    # ∫₀ᵇ ln(m0/m) dt = b − (m/K) L, written without the cancellation of that difference.
    Lam = (m0 / K) * (z + (1.0 - z) * log1p)
    c, s = np.cos(a), np.sin(a)
    return {
        "x": k * c * Lam,
        "y": k * s * Lam - 0.5 * g * b * b,
        "vx": k * c * L,
        "vy": k * s * L - g * b,
        "m": m0 - K * b,
        "L": L,
        "Lam": Lam,
    }


def _coast(bo, gravity):
    """(coast time τ, vertical impact speed w) from a burnout state, y(b + τ) = 0."""
    with np.errstate(invalid="ignore"):
        w = np.sqrt(bo["vy"] ** 2 + 2.0 * gravity * bo["y"])
    return (bo["vy"] + w) / gravity, w


def range_of(burn_time, angle, mass, exhaust_velocity, max_mass_flow, gravity):
    """x(tk) of the burn–coast flight (the seed's NLP objective with its constraint
    y(tk) = 0 solved for tk); elementwise."""
    bo = burnout(burn_time, angle, mass, exhaust_velocity, max_mass_flow, gravity)
    tau, _ = _coast(bo, np.asarray(gravity, float))
    return bo["x"] + bo["vx"] * tau


def sensitivity_to_burn_time(burn_time, angle, mass, exhaust_velocity, max_mass_flow, gravity):
    """∂R/∂t0 = τ (a_x + vx a_y / w) (m/s), positive for α < π/2: burn it all."""
    bo = burnout(burn_time, angle, mass, exhaust_velocity, max_mass_flow, gravity)
    g = np.asarray(gravity, float)
    tau, w = _coast(bo, g)
    accel = np.asarray(max_mass_flow, float) * np.asarray(exhaust_velocity, float) / bo["m"]
    a_x, a_y = accel * np.cos(angle), accel * np.sin(angle)
    return tau * (a_x + bo["vx"] * a_y / w)


def stationarity(angle, burn_time, mass, exhaust_velocity, max_mass_flow, gravity):
    """S(α) = k L cos²α − sin α · w, of the sign of ∂R/∂α (m/s); strictly decreasing."""
    bo = burnout(burn_time, angle, mass, exhaust_velocity, max_mass_flow, gravity)
    _, w = _coast(bo, np.asarray(gravity, float))
    c, s = np.cos(angle), np.sin(angle)
    return np.asarray(exhaust_velocity, float) * bo["L"] * c * c - s * w


def optimal_angle(burn_time, mass, exhaust_velocity, max_mass_flow, gravity):
    """(α*, on_ground_limit): the range-maximising constant angle (rad) for the given burn
    and whether it sits on the lift-off bound α_min; elementwise, by bisection of S."""
    b, m0, k, K, g = _arrays(burn_time, mass, exhaust_velocity, max_mass_flow, gravity)
    args = (b, m0, k, K, g)
    lower = np.arcsin(np.clip(m0 * g / (K * k), 0.0, 1.0))
    bound = ~(stationarity(lower, *args) > 0)
    lo, hi = lower.copy(), np.full(lower.shape, 0.5 * np.pi)
    for _ in range(MAX_BISECTIONS):
        mid = 0.5 * (lo + hi)
        done = (mid <= lo) | (mid >= hi) | bound
        if np.all(done):
            break
        up = stationarity(mid, *args) > 0
        lo = np.where(done | ~up, lo, mid)
        hi = np.where(done | up, hi, mid)
    return np.where(bound, lower, 0.5 * (lo + hi)), bound


def solve_batch(*, mass, exhaust_velocity, max_mass_flow, dry_mass, gravity=9.81):
    """Solve many maximum-range problems at once; the arguments broadcast like arrays.

    Returns arrays ``range``, ``burn_time``, ``thrust_angle`` (rad), ``final_time``,
    ``burnout_altitude``, ``burnout_speed``, ``max_altitude``, ``final_mass`` and
    ``on_ground_limit`` (the lift-off bound binds). Inputs are assumed valid (see
    `MaxRange`): thrust-to-weight > 1, 0 < dry mass < mass.
    """
    m0, k, K, mk, g = _arrays(mass, exhaust_velocity, max_mass_flow, dry_mass, gravity)
    b = (m0 - mk) / K
    angle, bound = optimal_angle(b, m0, k, K, g)
    bo = burnout(b, angle, m0, k, K, g)
    tau, _ = _coast(bo, g)
    apex = bo["y"] + np.maximum(bo["vy"], 0.0) ** 2 / (2.0 * g)
    return {
        "range": bo["x"] + bo["vx"] * tau,
        "burn_time": b,
        "thrust_angle": angle,
        "final_time": b + tau,
        "burnout_altitude": bo["y"],
        "burnout_speed": np.hypot(bo["vx"], bo["vy"]),
        "max_altitude": apex,
        "final_mass": bo["m"],
        "on_ground_limit": bound,
    }


def flight(problem: MaxRange, burn_time: float, angle: float, t):
    """States (x, y, vx, vy, m) at times `t` of the burn–coast flight, from the formulas."""
    veh, g = problem.vehicle, problem.gravity
    t = np.asarray(t, float)
    args = (veh.mass, veh.exhaust_velocity, veh.max_mass_flow, g)
    burning = burnout(np.minimum(t, burn_time), angle, *args)
    dt = np.maximum(t - burn_time, 0.0)
    return {
        "x": burning["x"] + burning["vx"] * dt,
        "y": burning["y"] + burning["vy"] * dt - 0.5 * g * dt * dt,
        "vx": burning["vx"],
        "vy": burning["vy"] - g * dt,
        "m": burning["m"],
    }


def applies(problem: MaxRange) -> str | None:
    return None


def solve(problem: MaxRange) -> Result:
    """The exact optimum (status UNVERIFIED until verified)."""
    start = time.perf_counter()
    veh = problem.vehicle
    out = solve_batch(
        mass=veh.mass,
        exhaust_velocity=veh.exhaust_velocity,
        max_mass_flow=veh.max_mass_flow,
        dry_mass=veh.dry_mass,
        gravity=problem.gravity,
    )
    b, angle, tk = float(out["burn_time"]), float(out["thrust_angle"]), float(out["final_time"])
    values = {
        name: float(out[name])
        for name in (
            "range",
            "burn_time",
            "final_time",
            "burnout_altitude",
            "burnout_speed",
            "max_altitude",
            "final_mass",
        )
    }
    values["thrust_angle_deg"] = math.degrees(angle)
    K = veh.max_mass_flow

    def thrust_angle(t):
        return np.full(np.shape(t), angle) if np.ndim(t) else angle

    def mass_flow(t):
        return np.where(np.asarray(t) < b, K, 0.0) if np.ndim(t) else (K if t < b else 0.0)

    t = np.concatenate(
        [np.linspace(0.0, b, SAMPLES_PER_PHASE), np.linspace(b, tk, SAMPLES_PER_PHASE)[1:]]
    )
    states = flight(problem, b, angle, t)
    flow = np.where(np.arange(t.size) < SAMPLES_PER_PHASE, K, 0.0)
    trajectory = Trajectory(
        t=t,
        states=states,
        controls={
            "mass_flow": flow,
            "thrust": flow * veh.exhaust_velocity,
            "thrust_angle": np.full(t.shape, angle),
        },
        events={"burnout": b, "landing": tk},
    )
    message = (
        "closed form: all propellant burnt at full flow, thrust angle from "
        "tan α = vx/|vy| at impact (thrust perpendicular to the impact velocity)"
    )
    if bool(out["on_ground_limit"]):
        message = (
            "closed form: all propellant burnt at full flow; the angle sits on the lift-off "
            f"bound arcsin(m0 g/(K k)) = {math.degrees(angle):.6g}° (a time-varying angle "
            "can fly further)"
        )
    return Result(
        problem.kind,
        METHOD,
        Status.UNVERIFIED,
        message,
        values,
        trajectory=trajectory,
        stats={"wall_time": time.perf_counter() - start},
        control_laws={"thrust_angle": thrust_angle, "mass_flow": mass_flow},
    )
