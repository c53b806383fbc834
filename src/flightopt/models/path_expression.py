"""A plane curve written as two formulas in the path parameter p ∈ [0, 1] (seed 003 §4).

The paper gives its path parametrically, in Cartesian (x(p), y(p)) or polar (r(p), φ(p))
form. The formulas are parsed by the whitelist of `wind_expression` (the text is never
evaluated by Python; only numbers, the names p, pi, e, the operators + - * / ** and the
functions listed there are translated into CasADi SX). CasADi differentiates the SX
exactly, so the curve comes with its first and second derivatives in p, and the same
straight-line code as for the wind formulas evaluates them on floats and NumPy arrays.
"""

from __future__ import annotations

import casadi

from . import formula
from .wind_expression import _Evaluator


def parse(text: object, key: str, p: casadi.SX) -> casadi.SX:
    """The SX expression of formula `text` in the parameter `p`.

    Raises `InvalidInputError(key, rule, text)` for anything that is not a formula.
    """
    return formula.parse(text, key, {"p": p}, "'10*cos(pi*p)'")


class CurveFormulas:
    """z(p) = (x(p), y(p)) and its derivatives z'(p), z''(p) from two formulas.

    ``CurveFormulas("10*cos(p)", "10*sin(p)", ("path.x", "path.y"))`` is Cartesian;
    with ``polar=True`` the formulas are r(p) and φ(p) (rad) about the origin and
    x = r cos φ, y = r sin φ. Calling it on p (a float or a NumPy array) returns
    (x, y, x', y', x'', y'') (floats or arrays).
    """

    def __init__(self, first: object, second: object, keys: tuple[str, str], polar=False):
        p = casadi.SX.sym("p")
        a = parse(first, keys[0], p)
        b = parse(second, keys[1], p)
        x, y = (a * casadi.cos(b), a * casadi.sin(b)) if polar else (a, b)
        dx, dy = casadi.jacobian(x, p), casadi.jacobian(y, p)
        ddx, ddy = casadi.jacobian(dx, p), casadi.jacobian(dy, p)
        # The straight-line evaluator takes three inputs (x, y, t for the wind): the
        # two unused ones are dummies here.
        unused = [casadi.SX.sym("unused_1"), casadi.SX.sym("unused_2")]
        self._evaluator = _Evaluator("path_curve", [p, *unused], [x, y, dx, dy, ddx, ddy])

    def __call__(self, p):
        if isinstance(p, float | int):
            return self._evaluator.scalar(float(p), 0.0, 0.0)
        return self._evaluator.array(p, 0.0, 0.0)
