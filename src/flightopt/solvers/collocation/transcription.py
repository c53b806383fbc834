"""The three transcriptions, each reduced to the same linear form.

On a phase of duration D with normalised time τ ∈ [0, 1] split into N equal intervals,
the states X live at `tau` (state points) and the dynamics F = f(X, U) are evaluated at
the subset `evaluation` of them, where the controls U live. Every scheme's defect
constraints are then linear in X and F:

    A · X − D · B · F = 0,

and a running cost integrates as D · Σ w_e L_e. So the NLP builder needs to know nothing
about the scheme. References: Betts, *Practical Methods for Optimal Control*, 2nd ed.,
§4.5 (trapezoidal, separated Hermite–Simpson); Garg et al., Automatica 46 (2010)
(Legendre–Gauss–Radau and its costate estimate).

Costates: with each defect row written as (state increment) − h·(weighted f), the
multiplier ν of the row estimates −c·λ at the row's time, λ being the costate with
H = L + λ·f and λ(T) = ∂φ/∂x(T) (the minimum principle's convention). `costate_rows`
lists those rows with their times and weights c.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import sparse

METHODS = ("hermite-simpson", "radau", "trapezoidal")
RADAU_DEGREE = 3
"""Collocation points per interval for LGR (order 2·3 − 1 = 5 on smooth arcs)."""


@dataclass(frozen=True)
class Scheme:
    name: str
    intervals: int
    tau: np.ndarray
    """State points in [0, 1]."""
    evaluation: np.ndarray
    """Indices into `tau` of the points where controls live and f is evaluated."""
    A: sparse.csr_matrix
    B: sparse.csr_matrix
    weights: np.ndarray
    """Quadrature weights on the evaluation points (sum 1)."""
    costate_rows: np.ndarray
    costate_tau: np.ndarray
    costate_weight: np.ndarray
    state_groups: tuple[np.ndarray, ...]
    """Per interval, the state points that span it (for interpolation)."""
    control_groups: tuple[np.ndarray, ...]
    """Per interval, positions in `evaluation` of the controls that span it."""

    def defects(self, X, F, D):
        """A·X − D·B·F for CasADi matrices X (states × points), F (states × evaluation
        points): slice differences where the scheme has them (the graph is 15–23 %
        smaller than sparse products, so CasADi builds the NLP faster), else the
        sparse products."""
        n = self.intervals
        h = 1.0 / n
        if self.name == "trapezoidal":
            return X[:, 1:] - X[:, :-1] - (D * h / 2) * (F[:, 1:] + F[:, :-1])
        if self.name == "hermite-simpson":
            import casadi as ca

            lo, mid, hi = slice(0, 2 * n - 1, 2), slice(1, 2 * n, 2), slice(2, 2 * n + 1, 2)
            simpson = X[:, hi] - X[:, lo] - (D * h / 6) * (F[:, lo] + 4 * F[:, mid] + F[:, hi])
            hermite = X[:, mid] - (X[:, lo] + X[:, hi]) / 2 - (D * h / 8) * (F[:, lo] - F[:, hi])
            return ca.horzcat(simpson, hermite)
        return _mtimes(X, self.A.T) - D * _mtimes(F, self.B.T)

    @property
    def control_tau(self) -> np.ndarray:
        return self.tau[self.evaluation]

    @property
    def order(self) -> int:
        """Order of accuracy on smooth solutions."""
        return {"trapezoidal": 2, "hermite-simpson": 4}.get(self.name, 2 * RADAU_DEGREE - 1)


def _mtimes(X, matrix):
    """X · matrix with `matrix` a SciPy sparse matrix, as a sparse CasADi product."""
    import casadi as ca

    coo = matrix.tocoo()
    sp = ca.Sparsity.triplet(coo.shape[0], coo.shape[1], coo.row.tolist(), coo.col.tolist())
    return ca.mtimes(X, ca.DM(sp, coo.data.tolist()))


def trapezoidal(n: int) -> Scheme:
    tau = np.linspace(0.0, 1.0, n + 1)
    h = 1.0 / n
    rows = np.arange(n)
    A = sparse.csr_matrix(
        (np.r_[-np.ones(n), np.ones(n)], (np.r_[rows, rows], np.r_[rows, rows + 1])),
        shape=(n, n + 1),
    )
    B = sparse.csr_matrix(
        (np.full(2 * n, h / 2), (np.r_[rows, rows], np.r_[rows, rows + 1])), shape=(n, n + 1)
    )
    w = np.full(n + 1, h)
    w[[0, -1]] = h / 2
    groups = tuple(np.array([k, k + 1]) for k in range(n))
    return Scheme(
        "trapezoidal",
        n,
        tau,
        np.arange(n + 1),
        A,
        B,
        w,
        rows,
        (tau[:-1] + tau[1:]) / 2,
        np.ones(n),
        groups,
        groups,
    )


def hermite_simpson(n: int) -> Scheme:
    """Separated form: nodes 2k and midpoints 2k+1, states and controls at both."""
    m = 2 * n + 1
    tau = np.linspace(0.0, 1.0, m)
    h = 1.0 / n
    k = np.arange(n)
    lo, mid, hi = 2 * k, 2 * k + 1, 2 * k + 2
    # Simpson rows 0..n-1: X_hi − X_lo − h/6 (F_lo + 4 F_mid + F_hi)
    # Hermite rows n..2n-1: X_mid − (X_lo + X_hi)/2 − h/8 (F_lo − F_hi)
    r1, r2 = k, n + k
    A = sparse.csr_matrix(
        (
            np.r_[-np.ones(n), np.ones(n), np.ones(n), -0.5 * np.ones(n), -0.5 * np.ones(n)],
            (np.r_[r1, r1, r2, r2, r2], np.r_[lo, hi, mid, lo, hi]),
        ),
        shape=(2 * n, m),
    )
    B = sparse.csr_matrix(
        (
            np.r_[
                np.full(n, h / 6),
                np.full(n, 4 * h / 6),
                np.full(n, h / 6),
                np.full(n, h / 8),
                np.full(n, -h / 8),
            ],
            (np.r_[r1, r1, r1, r2, r2], np.r_[lo, mid, hi, lo, hi]),
        ),
        shape=(2 * n, m),
    )
    w = np.zeros(m)
    np.add.at(w, lo, h / 6)
    np.add.at(w, mid, 4 * h / 6)
    np.add.at(w, hi, h / 6)
    groups = tuple(np.array([a, b, c]) for a, b, c in zip(lo, mid, hi, strict=True))
    return Scheme(
        "hermite-simpson",
        n,
        tau,
        np.arange(m),
        A,
        B,
        w,
        r1,
        tau[mid],
        np.ones(n),
        groups,
        groups,
    )


def _radau_basis(d: int):
    """Radau IIA points c_1..c_d (c_d = 1) with c_0 = 0, the differentiation matrix of
    the Lagrange basis on c_0..c_d at c_1..c_d, and the quadrature weights."""
    import casadi

    c = np.r_[0.0, casadi.collocation_points(d, "radau")]
    D = np.zeros((d, d + 1))
    for j in range(d + 1):
        others = np.delete(c, j)
        basis = np.poly1d(np.poly(others) / np.prod(c[j] - others))
        D[:, j] = np.polyder(basis)(c[1:])
    # Weights: ∫_0^1 of the Lagrange basis on the collocation points c_1..c_d.
    w = np.zeros(d)
    for i in range(d):
        others = np.delete(c[1:], i)
        basis = np.poly1d(np.poly(others) / np.prod(c[1 + i] - others))
        integral = np.polyint(basis)
        w[i] = integral(1.0) - integral(0.0)
    return c, D, w


def radau(n: int, degree: int = RADAU_DEGREE) -> Scheme:
    """Legendre–Gauss–Radau: in each interval states at c_0..c_d, controls and f at c_1..c_d."""
    c, D, w = _radau_basis(degree)
    h = 1.0 / n
    tau = np.r_[0.0, (np.arange(n)[:, None] + c[None, 1:]).ravel() * h]
    rows, cols, vals, brow, bcol, bval = [], [], [], [], [], []
    for j in range(n):
        first = j * degree  # state index of c_0 in this interval
        for i in range(degree):
            r = j * degree + i
            for l_ in range(degree + 1):
                rows.append(r)
                cols.append(first + l_)
                vals.append(D[i, l_])
            brow.append(r)
            bcol.append(j * degree + i)  # evaluation index
            bval.append(h)
    n_def = n * degree
    A = sparse.csr_matrix((vals, (rows, cols)), shape=(n_def, n * degree + 1))
    B = sparse.csr_matrix((bval, (brow, bcol)), shape=(n_def, n_def))
    evaluation = np.arange(1, n * degree + 1)
    weights = np.tile(w * h, n)
    state_groups = tuple(np.arange(j * degree, (j + 1) * degree + 1) for j in range(n))
    control_groups = tuple(np.arange(j * degree, (j + 1) * degree) for j in range(n))
    return Scheme(
        "radau",
        n,
        tau,
        evaluation,
        A,
        B,
        weights,
        np.arange(n_def),
        tau[evaluation],
        np.tile(w, n),
        state_groups,
        control_groups,
    )


def build(method: str, intervals: int) -> Scheme:
    if method == "trapezoidal":
        return trapezoidal(intervals)
    if method == "hermite-simpson":
        return hermite_simpson(intervals)
    if method == "radau":
        return radau(intervals)
    raise ValueError(f"unknown transcription {method!r}; choose one of {', '.join(METHODS)}")


def interpolate(tau_points: np.ndarray, values: np.ndarray, groups, tau_query) -> np.ndarray:
    """Piecewise Lagrange interpolation of `values` (at `tau_points`) interval by interval.

    `groups[j]` lists the points spanning interval j; intervals are the equal parts of
    [0, 1]. Outside an interval's points the polynomial is extrapolated (LGR has no
    control at the interval's start).
    """
    tau_query = np.atleast_1d(np.asarray(tau_query, float))
    n = len(groups)
    j = np.clip(np.floor(tau_query * n).astype(int), 0, n - 1)
    out = np.empty(tau_query.shape + values.shape[1:])
    for jj in np.unique(j):
        sel = j == jj
        pts = tau_points[groups[jj]]
        vals = values[groups[jj]]
        q = tau_query[sel]
        acc = 0.0
        for a in range(len(pts)):
            others = np.delete(pts, a)
            basis = np.prod((q[:, None] - others[None, :]) / (pts[a] - others[None, :]), axis=1)
            acc = acc + basis.reshape((-1,) + (1,) * (values.ndim - 1)) * vals[a]
        out[sel] = acc
    return out
