"""Minimum-time Zermelo navigation in the linear shear current u = −rate·y, v = 0, for any
start and target (MODELS.md §4; seed 000 eqs. 1–16, which put the target at the origin).

Along an extremal the heading obeys β̇ = rate·cos²β (seed eq. 2c), so tan β grows
linearly (eq. 3): tan β(t) = tan β_s + rate·t, and cos β never changes sign. Write
h = V/rate, τ = tan β, the branch s = sign(cos β) (s = +1 for β ∈ (−π/2, π/2), s = −1 for
β ∈ (π/2, 3π/2)), σ = √(1 + τ²) = s·sec β and L(β) = ln|sec β + tan β| = s·asinh τ.
Since dt = (h/V) sec²β dβ, integrating from β to the final heading β_e at (x_T, y_T):

    y(β) = y_T + h (sec β − sec β_e)                                   (eqs. 4–5)
    x(β) = x_T − (h/2)[L(β_e) − L(β) + (sec β − 2 sec β_e) tan β + tan β_e sec β_e]
               + y_T (tan β_e − tan β)                                  (eqs. 6–7)
    T    = (h/V)(tan β_e − tan β_s)                                     (eq. 9b)

The y_T term is the uniform part −rate·y_T of the current, flown for the remaining time
(tan β_e − tan β)/rate; with y_T = 0 these are MODELS.md §4's formulas.

Root finding in the final time, not in the headings. Scale lengths by h and times by
rate: θ = rate·T, Δ = (y_s − y_T)/h, c = s·Δ, ξ = (x_T − x_s)/h, η = y_T/h. The start
equation for y reads σ_s − σ_e = c with τ_e = τ_s + θ; its left side falls strictly from θ
to −θ as τ_s grows, so for each θ > |Δ| and branch there is exactly one solution,

    τ_s = −θ/2 − (c/2) q,   τ_e = θ/2 − (c/2) q,   q = √(1 + 4/(θ² − c²)),

and the start equation for x becomes one equation in θ per branch,

    ξ = D_s(θ) = (s/2)[asinh τ_e − asinh τ_s + c τ_s + θ σ_e] − η θ,

whose derivative is simply dD_s/dθ = s σ_e − η (differentiate with dσ_s = dσ_e). So D_s
is stationary only where sec β_e = y_T/h, which forces sec β_s = y_s/h: both critical
times are explicit (`_critical_w`), D_s is monotone between them, and each monotone
piece holds at most one root. The pieces end at an explicit bound past which
s·(D_s − ξ) > 0 (`_upper_bound`), so bracketing the pieces finds every extremal with no
guess, no grid, no poles (θ replaces the headings, whose sec and tan blow up at ±π/2)
and no mixing of branches (each root has T > 0 and both headings in its branch by
construction). The refinement is a safeguarded Newton iteration in w = √(θ − |Δ|), in
which D_s is smooth up to w = 0 (D_s − P ~ ±w there).

Two consequences. As θ → |Δ| both branches tend to flight straight along ±y, ending
with the drift P = −|Δ|(η + Δ/2); as θ → ∞, D_s ~ s θ²/4. One branch therefore always
changes sign: for V > 0 every target is reachable (fly to a height where the current
runs the right way). And several extremals need |y_T| > h and |y_s| > h on the same
side of y = 0 (where the current outruns the vehicle); with the target at the origin,
as in the seed, the extremal is unique.

The seed's symmetric case (eqs. 10–16, y_s = y_T = 0): τ_s = −θ/2, τ_e = θ/2, so
β_e = −β_s and T = (2h/V) tan β_e.
"""

from __future__ import annotations

import numpy as np

EPS = np.finfo(float).eps
MAX_ITERATIONS = 2200
"""Safeguarded Newton needs about 5–10 steps. The cap exceeds the halvings that span the
doubles (about 2100), the worst case of a root far below the top of its bracket."""
WEAK_SHEAR = 1e-18
"""Below this rate·(|y_s| + |y_T| + distance)/V the current changes T and the headings by
a relative amount of that order: the still-air answer is exact in doubles (and the scaled
problem would underflow)."""
N_PIECES = 3
"""Monotone pieces per branch: at most two critical times split (0, w_top]."""


def _wrap(beta):
    """Map angles in (−5π/2, 3π/2) to the branch convention [−π/2, 3π/2)."""
    return np.where(beta < -0.5 * np.pi, beta + 2.0 * np.pi, beta)


def _heading(tau, s):
    """β with tan β = τ in branch s (+1: (−π/2, π/2), −1: (π/2, 3π/2))."""
    return np.arctan(tau) + np.where(s > 0, 0.0, np.pi)


def _sum_stable(sigma, t):
    """σ + t for σ = √(1 + t²), without cancellation when t < 0."""
    with np.errstate(divide="ignore"):
        return np.where(t < 0, 1.0 / (sigma - t), sigma + t)


def _asinh_diff(a, b, a_minus_b):
    """asinh a − asinh b, given a − b exactly, accurate also when a and b are large or
    close: asinh a − asinh b = asinh(a√(1 + b²) − b√(1 + a²)), whose argument is
    rewritten as (a − b)(a + b)/(a√(1 + b²) + b√(1 + a²)) when a, b have one sign (divided
    through by ab when both exceed 1, so that nothing overflows)."""
    sa, sb = np.hypot(1.0, a), np.hypot(1.0, b)
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        same = np.sign(a) * np.sign(b) > 0
        large = np.minimum(np.abs(a), np.abs(b)) > 1.0
        small = a_minus_b * (a + b) / (a * sb + b * sa)
        big = a_minus_b * (1.0 / a + 1.0 / b) / (sb / b + sa / a)
        w = np.where(same, np.where(large, big, small), a * sb - b * sa)
    return np.arcsinh(w)


def _extremal(w, s, delta):
    """(θ, τ_s, τ_e, σ_s, σ_e) of the branch-s extremal with θ = |Δ| + w² (w > 0)."""
    ad = np.abs(delta)
    c = s * delta
    theta = ad + w * w
    g = w * np.sqrt(w * w + 2.0 * ad)  # √(θ² − c²), without forming w⁴
    cq = (c / g) * np.sqrt(g * g + 4.0)  # c·q, finite for tiny θ
    tau_s = -0.5 * theta - 0.5 * cq
    tau_e = 0.5 * theta - 0.5 * cq
    return theta, tau_s, tau_e, np.hypot(1.0, tau_s), np.hypot(1.0, tau_e)


def _residual(w, s, delta, xi, eta):
    """D_s(θ) − ξ and its derivative in w (module docstring), for w > 0.

    c τ_s + θ σ_e is regrouped as θ(σ_s + κτ_s) − κ τ_s w² − cθ (κ = sign c): as w → 0,
    τ_s → −κ∞ and the two original terms cancel; the regrouped ones stay bounded.
    """
    theta, tau_s, tau_e, sigma_s, sigma_e = _extremal(w, s, delta)
    c = s * delta
    kappa = np.sign(c)
    bracket = (
        _asinh_diff(tau_e, tau_s, theta)
        + theta * _sum_stable(sigma_s, kappa * tau_s)
        - kappa * tau_s * w * w
        - c * theta
    )
    f = 0.5 * s * bracket - eta * theta - xi
    df = 2.0 * (s * w * sigma_e - eta * w)
    return f, df


def _critical_w(s, delta, eta):
    """The two w at which dD_s/dθ = 0 (NaN where absent), shape (..., 2).

    dD_s/dθ = 0 means σ_e = sη and then σ_s = s(η + Δ) = s·y_s/h: both need
    s·y/h ≥ 1. With m = √(σ² − 1), τ_e = ±m_e, τ_s = ±m_s and θ = τ_e − τ_s > 0 is
    m_e + m_s or |m_e − m_s|; w² = (θ² − Δ²)/(θ + |Δ|) with θ² − Δ² = 2(σ_sσ_e − 1 ± m_e m_s),
    the minus sign written as 2Δ²/(σ_sσ_e − 1 + m_e m_s) to avoid cancellation.
    """
    se, ss = s * eta, s * (eta + delta)
    ok = (se >= 1.0) & (ss >= 1.0)
    with np.errstate(invalid="ignore", divide="ignore"):
        me, ms = np.sqrt(se * se - 1.0), np.sqrt(ss * ss - 1.0)
        p = ss * se - 1.0 + me * ms
        ad = np.abs(delta)
        w_plus = np.sqrt(2.0 * p / (me + ms + ad))
        w_minus = np.sqrt(2.0 * delta * delta / (p * (np.abs(me - ms) + ad)))
    w = np.stack([w_plus, w_minus], axis=-1)
    return np.where(ok[..., None] & np.isfinite(w) & (w > 0), w, np.nan)


def _upper_bound(delta, xi, eta):
    """w beyond which s(D_s − ξ) > 0 in both branches.

    asinh τ_e > asinh τ_s, and splitting on |τ_s| ≥ θ/2 or |τ_e| > θ/2 gives
    c τ_s + θ σ_e ≥ θ(θ − 3|c|)/2, so s(D_s − ξ) ≥ θ(θ − 3|Δ|)/4 − |η|θ − |ξ|, positive
    from the larger root θ_hi of that quadratic on.
    """
    b = 3.0 * np.abs(delta) + 4.0 * np.abs(eta)
    theta_hi = 0.5 * (b + np.sqrt(b * b + 16.0 * np.abs(xi)))
    return np.sqrt(np.maximum(theta_hi - np.abs(delta), 0.0))


def _refine(lo, hi, f_lo, f_hi, s, delta, xi, eta):
    """Root in (lo, hi] of a residual monotone there with f_lo·f_hi ≤ 0, elementwise:
    Newton's step where it stays inside the bracket and halves the step before last,
    bisection otherwise (Numerical Recipes' rtsafe), to a relative 4ε in w. Only the
    unconverged elements are iterated, so a rare root many decades below its bracket's
    top (a flight of 1e-100 h) costs its own halvings, not the batch's."""
    w = lo - f_lo * (hi - lo) / (f_hi - f_lo)  # false position, kept off the ends
    w = np.clip(w, lo + 0.25 * (hi - lo), hi - 0.25 * (hi - lo))
    w = np.where(f_hi == 0, hi, w)
    a, b, fa, step_old = lo.copy(), hi.copy(), f_lo.copy(), hi - lo
    todo = np.flatnonzero(f_hi != 0)
    for _ in range(MAX_ITERATIONS):
        if todo.size == 0:
            break
        wk, ak, bk, fak = w[todo], a[todo], b[todo], fa[todo]
        f, df = _residual(wk, s[todo], delta[todo], xi[todo], eta[todo])
        same = np.sign(f) == np.sign(fak)
        ak, fak = np.where(same, wk, ak), np.where(same, f, fak)
        bk = np.where(same, bk, wk)
        with np.errstate(divide="ignore", invalid="ignore"):
            newton = wk - f / df
        inside = (newton > ak) & (newton < bk)
        use_newton = inside & (np.abs(newton - wk) < 0.5 * np.abs(step_old[todo]))
        w_next = np.where(use_newton, newton, 0.5 * (ak + bk))
        tol = 4.0 * EPS * np.abs(w_next)
        finished = (f == 0) | (np.abs(w_next - wk) <= tol) | (bk - ak <= tol)
        w[todo] = np.where(f == 0, wk, w_next)
        a[todo], b[todo], fa[todo] = ak, bk, fak
        step_old[todo] = np.where(use_newton, newton - wk, 0.5 * (bk - ak))
        todo = todo[~finished]
    return w


def _extremals_scaled(delta, xi, eta):
    """Every extremal of the scaled problem: (θ, β_s, β_e), each shape (..., 2·N_PIECES + 1),
    NaN where a slot holds none. The last slot is flight straight along ±y (θ = |Δ|),
    an extremal only if the target lies exactly on its drift path."""
    shape = np.shape(delta)
    s = np.array([1.0, -1.0]).reshape((1,) * len(shape) + (2,))
    d, x, e = (np.asarray(a)[..., None] for a in (delta, xi, eta))
    crit = _critical_w(s, d, e)  # (..., 2, 2)
    w_top = 2.0 * np.fmax(_upper_bound(d, x, e), np.nanmax(np.fmax(crit, 0.0), axis=-1))
    zero = np.zeros(np.shape(w_top))
    points = np.sort(np.concatenate([zero[..., None], crit, w_top[..., None]], axis=-1))
    points = np.where(np.isnan(points), w_top[..., None], points)  # absent → empty piece
    f0 = -np.abs(d) * (e + 0.5 * d) - x  # P − ξ, the limit w → 0
    with np.errstate(invalid="ignore", divide="ignore"):
        f_points, _ = _residual(points, s[..., None], d[..., None], x[..., None], e[..., None])
    f_points = np.where(points == 0, f0[..., None], f_points)
    lo, hi = points[..., :-1], points[..., 1:]
    f_lo, f_hi = f_points[..., :-1], f_points[..., 1:]
    root = (hi > lo) & (f_lo != 0) & (np.sign(f_lo) * np.sign(f_hi) <= 0) & np.isfinite(f_hi)

    args = np.broadcast_arrays(
        lo, hi, f_lo, f_hi, s[..., None], d[..., None], x[..., None], e[..., None]
    )
    flat = [a.reshape(-1)[root.reshape(-1)] for a in args]
    with np.errstate(invalid="ignore", divide="ignore"):
        w_root = _refine(*flat)
        theta, tau_s, tau_e, _, _ = _extremal(w_root, flat[4], flat[5])
    out = np.full((3, *root.shape), np.nan)
    out[0][root] = theta
    out[1][root] = _heading(tau_s, flat[4])
    out[2][root] = _heading(tau_e, flat[4])
    out = out.reshape(3, *shape, 2 * N_PIECES)

    # The straight ±y flight, where f(0) = 0 exactly (it is both branches' limit).
    straight = (f0[..., 0] == 0) & (delta != 0)
    up = np.where(delta < 0, 0.5 * np.pi, -0.5 * np.pi)
    extra = np.where(straight, [np.abs(delta), up, up], np.nan)
    return tuple(np.concatenate([out[i], extra[i][..., None]], axis=-1) for i in range(3))


def extremals(x_start, y_start, x_target, y_target, airspeed, rate):
    """Every extremal from (x_start, y_start) to (x_target, y_target), fastest first.

    Arguments broadcast like NumPy arrays (SI units; rate in 1/s, either sign; airspeed
    > 0). Returns a dict of arrays with a trailing axis k (the most extremals any element
    has, at least 1), NaN-padded: `final_time`, `initial_heading`, `final_heading`
    (radians, branch convention [−π/2, 3π/2); ±π/2 only for straight ±y flight), and
    `n_extremals` (no trailing axis). rate = 0 gives the straight line; start = target
    gives T = 0 with NaN headings (any heading, no flight). airspeed = 0 is a drifter: it
    arrives only at targets downstream on its line y = y_s (NaN headings). Invalid input
    (airspeed < 0, non-finite values) gives no extremal.
    """
    xs, ys, xt, yt, V, r = np.broadcast_arrays(
        *(
            np.asarray(a, dtype=float)
            for a in (x_start, y_start, x_target, y_target, airspeed, rate)
        )
    )
    valid = np.isfinite(xs + ys + xt + yt + V + r) & (V > 0)
    flip = r < 0  # u = −rate·y with rate < 0 is the mirror image in y (β → −β)
    rr = np.where(valid & (r != 0), np.abs(r), 1.0)
    VV = np.where(valid, V, 1.0)
    with np.errstate(over="ignore", under="ignore"):
        per_h = rr / VV  # 1/h (h = V/rate may overflow)
        sign_y = np.where(flip, -1.0, 1.0)
        delta = np.where(valid, sign_y * (ys - yt) * per_h, 0.0)
        xi = np.where(valid, (xt - xs) * per_h, 1.0)
        eta = np.where(valid, sign_y * yt * per_h, 0.0)
    theta, beta_s, beta_e = _extremals_scaled(delta, xi, eta)
    T = theta / rr[..., None]
    flip_k = flip[..., None]
    beta_s = np.where(flip_k, _wrap(-beta_s), beta_s)
    beta_e = np.where(flip_k, _wrap(-beta_e), beta_e)

    # One-slot answers overwrite the general one: still air (or a shear too weak to show in
    # doubles) flies the straight line; a
    # vehicle without airspeed drifts with the current along y = y_s, so it reaches only
    # targets downstream on that line (the one case of an unreachable target); start =
    # target needs no flight (any heading).
    dx, dy = xt - xs, yt - ys
    finite = np.isfinite(xs + ys + xt + yt + V + r)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        drift_time = dx / (-r * ys)
    line = _wrap(np.arctan2(dy, dx))
    home = finite & (V >= 0) & (dx == 0) & (dy == 0)
    drifts = finite & (V == 0) & (dy == 0) & np.isfinite(drift_time) & (drift_time > 0)
    with np.errstate(over="ignore", invalid="ignore"):
        shear = np.abs(r) * (np.abs(ys) + np.abs(yt) + np.hypot(dx, dy))
    still = valid & (shear < WEAK_SHEAR * VV)
    answered = valid & ~still & ~home
    for mask, time, heading in (
        (still & ~home, np.hypot(dx, dy) / VV, line),
        (drifts, drift_time, np.nan),
        (home, 0.0, np.nan),
    ):
        for a, value in ((T, time), (beta_s, heading), (beta_e, heading)):
            a[mask] = np.nan
            a[..., 0] = np.where(mask, value, a[..., 0])
        answered |= mask
    T[~answered] = np.nan

    order = np.argsort(np.where(np.isnan(T), np.inf, T), axis=-1, kind="stable")
    T, beta_s, beta_e = (np.take_along_axis(a, order, axis=-1) for a in (T, beta_s, beta_e))
    beta_s = np.where(np.isnan(T), np.nan, beta_s)
    beta_e = np.where(np.isnan(T), np.nan, beta_e)
    n = np.sum(~np.isnan(T), axis=-1)
    k = int(n.max(initial=1))
    return {
        "final_time": T[..., :k],
        "initial_heading": beta_s[..., :k],
        "final_heading": beta_e[..., :k],
        "n_extremals": n,
    }


def minimum_time(x_start, y_start, x_target, y_target, airspeed, rate):
    """The time-optimal flight in the shear current u = −rate·y (fastest extremal).

    Arguments broadcast like NumPy arrays. Returns a dict of arrays: `final_time` (s),
    `initial_heading`, `final_heading` (rad, branch convention [−π/2, 3π/2)),
    `reachable` (bool) and `n_extremals` (how many extremals reach the target; the
    answer is the fastest). With airspeed > 0 every target is reachable (module
    docstring); `reachable` is False only for a drifter (airspeed = 0) off its
    downstream line, and for invalid input (airspeed < 0, NaN, inf).
    """
    ext = extremals(x_start, y_start, x_target, y_target, airspeed, rate)
    n = ext["n_extremals"]
    return {
        "final_time": ext["final_time"][..., 0],
        "initial_heading": ext["initial_heading"][..., 0],
        "final_heading": ext["final_heading"][..., 0],
        "reachable": n > 0,
        "n_extremals": n,
    }


def heading_law(initial_heading, rate):
    """β(t) of the extremal from β_s = initial_heading: tan β = tan β_s + rate·t in the
    branch of β_s (seed eq. 3), returned as a function of t broadcasting with β_s."""
    beta_s = np.asarray(initial_heading, dtype=float)
    s = np.where(np.cos(beta_s) >= 0, 1.0, -1.0)
    tau_s = np.tan(beta_s)

    def beta(t):
        return _heading(tau_s + rate * np.asarray(t, dtype=float), s)

    return beta


def path(x_start, y_start, initial_heading, final_time, airspeed, rate, t):
    """x(t), y(t) along the extremal from the start with heading β_s, analytically; t is
    clipped to [0, final_time]. From the start (eqs. 4–7 integrated from β_s, τ = tan β,
    σ = √(1 + τ²), branch s, h = V/rate, any sign of rate):

        y = y_s + h s (σ − σ_s),
        x = x_s + (h s/2)[asinh τ − asinh τ_s − σ τ + σ_s τ_s] + (h s σ_s − y_s)(τ − τ_s),

    with τ − τ_s = rate·t; rate = 0 is the straight line.
    """
    xs, ys, beta_s, T, V, r, t = np.broadcast_arrays(
        *(
            np.asarray(a, dtype=float)
            for a in (x_start, y_start, initial_heading, final_time, airspeed, rate, t)
        )
    )
    t = np.clip(t, 0.0, T)
    s = np.where(np.cos(beta_s) >= 0, 1.0, -1.0)
    still = r == 0
    rr = np.where(still, 1.0, r)
    h = V / rr
    tau_s = np.tan(beta_s)
    d_tau = rr * t
    tau = tau_s + d_tau
    sigma_s, sigma = np.hypot(1.0, tau_s), np.hypot(1.0, tau)
    # Regrouped so that nothing cancels when τ and τ_s are large (flight near ±y):
    # σ − σ_s = Δτ(τ + τ_s)/(σ + σ_s), and the algebraic part of x, στ − σ_sτ_s − 2σ_sΔτ,
    # equals −Δτ(A + 1 − Δτ(τ + τ_s))/(σ + σ_s) with A = σσ_s − ττ_s.
    d_sigma = d_tau * (tau + tau_s) / (sigma + sigma_s)
    prod = tau * tau_s
    with np.errstate(divide="ignore", invalid="ignore"):
        a = np.where(
            prod > 0,
            (1.0 + tau * tau + tau_s * tau_s) / (sigma * sigma_s + prod),
            sigma * sigma_s - prod,
        )
    algebraic = d_tau * (a + 1.0 - d_tau * (tau + tau_s)) / (sigma + sigma_s)
    y = ys + h * s * d_sigma
    x = xs + 0.5 * h * s * (_asinh_diff(tau, tau_s, d_tau) + algebraic) - ys * d_tau
    x = np.where(still, xs + V * np.cos(beta_s) * t, x)
    y = np.where(still, ys + V * np.sin(beta_s) * t, y)
    return x, y
