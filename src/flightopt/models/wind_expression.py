"""A wind field written as two formulas in x, y and t (MODELS.md §4).

A user who wants a wind the analytic fields in `wind` do not cover writes it as text,
``Expression("exp(-x**2 - y**2 + 0.25)*y", "0")``. The text is never evaluated by
Python: it is parsed with `ast` and only a whitelist of numbers, names, operators and
functions is translated, node by node, into a CasADi SX expression. Anything else is an
`InvalidInputError` that names the construct, so a scenario file cannot run code.

From the SX expression CasADi derives the exact gradient (`casadi.jacobian`), and both
serve three callers:

- collocation, with CasADi symbols: the SX functions are called on them and return
  expressions (inlined for SX, a call node for MX);
- the ODE right-hand side of shooting and of the re-simulation, with one point at a
  time: calling a `casadi.Function` from Python costs ~15 µs, so the SX algorithm is
  also translated into a straight-line Python function on floats (~1–2 µs);
- plotting and tests, with NumPy arrays: the same straight-line code on NumPy ufuncs.

The straight-line code is generated from CasADi's instruction list, never from the
user's text: it contains only register names, float literals and calls of a fixed
table of functions, and runs without builtins.
"""

from __future__ import annotations

import ast
import math
from dataclasses import dataclass, field
from typing import Any

import casadi
import numpy as np

from ..errors import InvalidInputError
from . import _backend as B

MAX_LENGTH = 500
"""Longest formula accepted, in characters: wind formulas are short; a limit keeps the
parser and CasADi far from their recursion limits."""

MAX_EXPONENT = 100.0
"""Largest constant exponent accepted in magnitude (x**100 already over- or underflows
for |x| > 1200 or < 0.001; larger exponents are typos or attempts to overflow)."""

_NAMES = {"x", "y", "t", "pi", "e"}
_CONSTANTS = {"pi": math.pi, "e": math.e}


def _fold(function):
    """min/max of any number of arguments from CasADi's two-argument fmin/fmax."""

    def reduce(*args):
        result = args[0]
        for arg in args[1:]:
            result = function(result, arg)
        return result

    return reduce


# name -> (number of arguments; None = two or more, builder from SX arguments)
_FUNCTIONS: dict[str, tuple[int | None, Any]] = {
    "exp": (1, casadi.exp),
    "log": (1, casadi.log),
    "sqrt": (1, casadi.sqrt),
    "sin": (1, casadi.sin),
    "cos": (1, casadi.cos),
    "tan": (1, casadi.tan),
    "atan": (1, casadi.atan),
    "atan2": (2, casadi.atan2),
    "sinh": (1, casadi.sinh),
    "cosh": (1, casadi.cosh),
    "tanh": (1, casadi.tanh),
    "abs": (1, casadi.fabs),
    "hypot": (2, casadi.hypot),
    "min": (None, _fold(casadi.fmin)),
    "max": (None, _fold(casadi.fmax)),
}

_BINARY = {ast.Add: "+", ast.Sub: "-", ast.Mult: "*", ast.Div: "/", ast.Pow: "**"}
_OTHER_OPERATORS = {
    ast.Mod: "%",
    ast.FloorDiv: "//",
    ast.MatMult: "@",
    ast.BitXor: "^",
    ast.BitAnd: "&",
    ast.BitOr: "|",
    ast.LShift: "<<",
    ast.RShift: ">>",
    ast.Not: "not",
    ast.Invert: "~",
}
_ALLOWED_OPERATORS = "a formula may use + - * / ** and unary minus"

# What the user wrote, in words, for constructs that are not allowed.
_FORBIDDEN = {
    ast.Attribute: "attribute access ('.') is not allowed",
    ast.Subscript: "subscripts ([...]) are not allowed",
    ast.Lambda: "lambda is not allowed",
    ast.NamedExpr: "assignments are not allowed; a formula is one expression",
    ast.ListComp: "comprehensions are not allowed",
    ast.SetComp: "comprehensions are not allowed",
    ast.DictComp: "comprehensions are not allowed",
    ast.GeneratorExp: "comprehensions are not allowed",
    ast.JoinedStr: "strings are not allowed",
    ast.Compare: "comparisons are not allowed",
    ast.BoolOp: "'and' and 'or' are not allowed",
    ast.IfExp: "conditional expressions (a if c else b) are not allowed",
    ast.Tuple: "a formula is one expression, not a tuple",
    ast.List: "lists are not allowed",
    ast.Set: "sets are not allowed",
    ast.Dict: "dicts are not allowed",
    ast.Starred: "starred arguments (*) are not allowed",
}


class _Translator:
    """Turns a parsed formula into SX, raising `InvalidInputError` at the first node that
    is not on the whitelist."""

    def __init__(self, key: str, text: str, symbols: dict[str, casadi.SX]) -> None:
        self.key, self.text, self.symbols = key, text, symbols

    def fail(self, rule: str):
        raise InvalidInputError(self.key, rule, self.text)

    def translate(self, node: ast.AST) -> casadi.SX:
        if isinstance(node, ast.Constant):
            return self.constant(node)
        if isinstance(node, ast.Name):
            return self.name(node.id)
        if isinstance(node, ast.UnaryOp):
            if isinstance(node.op, ast.USub):
                return -self.translate(node.operand)
            if isinstance(node.op, ast.UAdd):
                return self.translate(node.operand)
            self.fail(
                f"operator {_OTHER_OPERATORS[type(node.op)]!r} is not allowed; {_ALLOWED_OPERATORS}"
            )
        if isinstance(node, ast.BinOp):
            return self.binary(node)
        if isinstance(node, ast.Call):
            return self.call(node)
        self.fail(_FORBIDDEN.get(type(node), f"{type(node).__name__} is not allowed"))

    def constant(self, node: ast.Constant) -> casadi.SX:
        value = node.value
        if isinstance(value, str | bytes):
            self.fail("strings are not allowed")
        if isinstance(value, bool) or not isinstance(value, int | float):
            self.fail(f"the constant {value!r} is not allowed; only real numbers are")
        try:
            number = float(value)
        except OverflowError:  # an integer literal with hundreds of digits
            number = math.inf
        if not math.isfinite(number):
            digits = ast.get_source_segment(self.text, node) or ""
            shown = digits if len(digits) <= 20 else digits[:12] + "…"
            self.fail(f"the number {shown} is too large")
        return casadi.SX(number)

    def name(self, name: str) -> casadi.SX:
        if name in self.symbols:
            return self.symbols[name]
        if name in _CONSTANTS:
            return casadi.SX(_CONSTANTS[name])
        if name in _FUNCTIONS:
            self.fail(f"{name!r} is a function: call it, as in {name}(x)")
        self.fail(f"unknown name {name!r}; a formula may use x, y, t and pi, e")

    def binary(self, node: ast.BinOp) -> casadi.SX:
        op = type(node.op)
        if op not in _BINARY:
            hint = " (write powers as **)" if op is ast.BitXor else ""
            self.fail(
                f"operator {_OTHER_OPERATORS[op]!r} is not allowed; {_ALLOWED_OPERATORS}{hint}"
            )
        left, right = self.translate(node.left), self.translate(node.right)
        if op is ast.Pow:
            # CasADi folds constant subexpressions, so this catches 10*100 and 2**2**2**2**2
            # as well as a literal 1000.
            if right.is_constant() and not abs(float(right)) <= MAX_EXPONENT:
                self.fail(
                    f"the exponent {float(right):g} is too large: a constant exponent "
                    f"must lie within ±{MAX_EXPONENT:g}"
                )
            return left**right
        if op is ast.Add:
            return left + right
        if op is ast.Sub:
            return left - right
        if op is ast.Mult:
            return left * right
        return left / right

    def call(self, node: ast.Call) -> casadi.SX:
        if isinstance(node.func, ast.Attribute):
            self.fail(_FORBIDDEN[ast.Attribute])
        if not isinstance(node.func, ast.Name):
            self.fail("only the named functions may be called, as in exp(x)")
        name = node.func.id
        if name not in _FUNCTIONS:
            self.fail(f"unknown function {name!r}; a formula may call {', '.join(_FUNCTIONS)}")
        if node.keywords:
            self.fail(f"{name}() takes no keyword arguments")
        for arg in node.args:
            if isinstance(arg, ast.Starred):
                self.fail(_FORBIDDEN[ast.Starred])
        arity, build = _FUNCTIONS[name]
        n = len(node.args)
        if arity is None and n < 2:
            self.fail(f"{name}() takes at least 2 arguments, got {n}")
        if arity is not None and n != arity:
            plural = "" if arity == 1 else "s"
            self.fail(f"{name}() takes {arity} argument{plural}, got {n}")
        return build(*[self.translate(arg) for arg in node.args])


def syntax_tree(text: object, key: str, kind: str, example: str) -> tuple[str, ast.AST]:
    """The stripped text of a formula and its syntax tree, or `InvalidInputError(key, …)`.

    `kind` completes "must be a formula …" in messages ("in x, y and t"); `example` is
    shown for an empty formula. Shared by every formula flightopt reads.
    """
    if isinstance(text, int | float) and not isinstance(text, bool):
        text = repr(float(text))
    if not isinstance(text, str):
        raise InvalidInputError(key, "must be a formula (a string) or a number", text)
    if not text.strip():
        raise InvalidInputError(key, f"must be a formula {kind}, e.g. {example}", text)
    if len(text) > MAX_LENGTH:
        raise InvalidInputError(
            key, f"a formula may have at most {MAX_LENGTH} characters, this one has {len(text)}"
        )
    try:
        return text.strip(), ast.parse(text.strip(), mode="eval")
    except SyntaxError as exc:
        raise InvalidInputError(key, _syntax_rule(text.strip(), exc), text) from None
    except (ValueError, RecursionError, MemoryError):  # NUL bytes; nesting the parser refuses
        raise InvalidInputError(key, "is not a valid formula", text) from None


def translate(translator, key: str, text: str, tree: ast.AST, symbols) -> casadi.SX:
    """`tree` in SX by `translator` (a `_Translator` class), refusing deep nesting."""
    try:
        return translator(key, text, symbols).translate(tree.body)
    except RecursionError:
        raise InvalidInputError(key, "is nested too deeply", text) from None


def parse(text: object, key: str, symbols: dict[str, casadi.SX]) -> tuple[casadi.SX, bool]:
    """The SX expression of formula `text` in `symbols` (x, y, t) and whether it mentions t.

    Raises `InvalidInputError(key, rule, text)` for anything that is not a formula.
    """
    text, tree = syntax_tree(text, key, "in x, y and t", "'-0.5*y'")
    expression = translate(_Translator, key, text, tree, symbols)
    uses_t = any(isinstance(n, ast.Name) and n.id == "t" for n in ast.walk(tree))
    return expression, uses_t


def _syntax_rule(text: str, exc: SyntaxError) -> str:
    """Why `text` is no expression: statements (assignments) get their own words, since
    `x = 1` is a syntax error only in eval mode; for the rest, Python's reason."""
    try:
        module = ast.parse(text, mode="exec")
    except (SyntaxError, ValueError, RecursionError, MemoryError):
        where = f" at column {exc.offset}" if exc.offset else ""
        return f"is not a valid formula: {exc.msg}{where}"
    statements = module.body
    if any(isinstance(s, ast.Assign | ast.AugAssign | ast.AnnAssign) for s in statements):
        return "assignments are not allowed; a formula is one expression"
    return "statements are not allowed; a formula is one expression"


# -- straight-line Python from CasADi's SX algorithm ------------------------------------

# opcode -> Python template of the operation on registers {0}, {1}
_TEMPLATES = {
    casadi.OP_ASSIGN: "{0}",
    casadi.OP_ADD: "{0} + {1}",
    casadi.OP_SUB: "{0} - {1}",
    casadi.OP_MUL: "{0} * {1}",
    casadi.OP_DIV: "{0} / {1}",
    casadi.OP_NEG: "-{0}",
    casadi.OP_SQ: "{0} * {0}",
    casadi.OP_TWICE: "{0} + {0}",
    casadi.OP_INV: "1.0 / {0}",
    casadi.OP_POW: "pow({0}, {1})",
    casadi.OP_CONSTPOW: "pow({0}, {1})",
    casadi.OP_LT: "lt({0}, {1})",
    casadi.OP_LE: "le({0}, {1})",
    casadi.OP_EQ: "eq({0}, {1})",
    casadi.OP_NE: "ne({0}, {1})",
    casadi.OP_NOT: "not_({0})",
    casadi.OP_AND: "and_({0}, {1})",
    casadi.OP_OR: "or_({0}, {1})",
    casadi.OP_IF_ELSE_ZERO: "if_else_zero({0}, {1})",
}
_UNARY = "exp log sqrt sin cos tan asin acos atan sinh cosh tanh asinh acosh atanh"
for _name in [*_UNARY.split(), "floor", "ceil", "fabs", "sign", "log1p", "expm1"]:
    _TEMPLATES[getattr(casadi, f"OP_{_name.upper()}")] = _name + "({0})"
for _name in ["fmin", "fmax", "fmod", "copysign", "atan2", "hypot"]:
    _TEMPLATES[getattr(casadi, f"OP_{_name.upper()}")] = _name + "({0}, {1})"


def _sign(a: float) -> float:
    return 1.0 if a > 0 else -1.0 if a < 0 else a * 0.0  # 0 → 0, NaN → NaN, as in CasADi


_MATH: dict[str, Any] = {
    name: getattr(math, name)
    for name in [*_UNARY.split(), "fabs", "log1p", "expm1", "fmod", "copysign", "atan2"]
}
_MATH.update(
    pow=math.pow,  # not **, which turns (-8.0)**(1/3) into a complex number
    hypot=math.hypot,
    floor=lambda a: float(math.floor(a)),
    ceil=lambda a: float(math.ceil(a)),
    sign=_sign,
    fmin=lambda a, b: b if a != a or b < a else a,  # C's fmin: NaN loses
    fmax=lambda a, b: b if a != a or b > a else a,
    lt=lambda a, b: float(a < b),
    le=lambda a, b: float(a <= b),
    eq=lambda a, b: float(a == b),
    ne=lambda a, b: float(a != b),
    not_=lambda a: float(not a),
    and_=lambda a, b: float(bool(a) and bool(b)),
    or_=lambda a, b: float(bool(a) or bool(b)),
    if_else_zero=lambda c, a: a if c else 0.0,
)

_NUMPY: dict[str, Any] = {
    name: getattr(np, name) for name in ["exp", "log", "sqrt", "sin", "cos", "tan"]
}
_NUMPY.update(
    asin=np.arcsin,
    acos=np.arccos,
    atan=np.arctan,
    sinh=np.sinh,
    cosh=np.cosh,
    tanh=np.tanh,
    asinh=np.arcsinh,
    acosh=np.arccosh,
    atanh=np.arctanh,
    floor=np.floor,
    ceil=np.ceil,
    fabs=np.abs,
    sign=np.sign,
    log1p=np.log1p,
    expm1=np.expm1,
    fmin=np.fmin,
    fmax=np.fmax,
    fmod=np.fmod,
    copysign=np.copysign,
    atan2=np.arctan2,
    hypot=np.hypot,
    pow=np.power,
    lt=lambda a, b: np.less(a, b) * 1.0,  # floats, not bools: bools do not subtract
    le=lambda a, b: np.less_equal(a, b) * 1.0,
    eq=lambda a, b: np.equal(a, b) * 1.0,
    ne=lambda a, b: np.not_equal(a, b) * 1.0,
    not_=lambda a: np.logical_not(a) * 1.0,
    and_=lambda a, b: np.logical_and(a, b) * 1.0,
    or_=lambda a, b: np.logical_or(a, b) * 1.0,
    if_else_zero=lambda c, a: np.where(c != 0, a, 0.0),
)


def _straight_line_source(function: casadi.Function) -> str:
    """Python source of `function` (scalar inputs and outputs), one line per instruction."""
    n_out = function.n_out()
    lines = ["def evaluate(i0, i1, i2):"]
    lines += [f"    o{k} = 0.0" for k in range(n_out)]
    for k in range(function.n_instructions()):
        op = function.instruction_id(k)
        inputs, outputs = function.instruction_input(k), function.instruction_output(k)
        if op == casadi.OP_INPUT:
            lines.append(f"    w{outputs[0]} = i{inputs[0]}")
        elif op == casadi.OP_OUTPUT:
            lines.append(f"    o{outputs[0]} = w{inputs[0]}")
        elif op == casadi.OP_CONST:
            lines.append(f"    w{outputs[0]} = {float(function.instruction_constant(k))!r}")
        elif op in _TEMPLATES:
            args = [f"w{i}" for i in inputs]
            lines.append(f"    w{outputs[0]} = " + _TEMPLATES[op].format(*args))
        else:
            raise NotImplementedError(f"CasADi operation {op} has no Python translation")
    lines.append("    return (" + "".join(f"o{k}, " for k in range(n_out)) + ")")
    return "\n".join(lines)


def _straight_line(function: casadi.Function, library: dict[str, Any]):
    namespace = {"__builtins__": {}, "inf": math.inf, "nan": math.nan, **library}
    code = compile(_straight_line_source(function), f"<wind formula {function.name()}>", "exec")
    exec(code, namespace)
    return namespace["evaluate"]


class _Evaluator:
    """One `casadi.Function` of (x, y, t) with scalar outputs, callable on floats, on
    NumPy arrays (broadcast) and on CasADi symbols."""

    def __init__(self, name: str, inputs: list[casadi.SX], outputs: list[casadi.SX]) -> None:
        self.function = casadi.Function(name, inputs, [casadi.densify(o) for o in outputs])
        self._floats = _straight_line(self.function, _MATH)
        self._arrays = _straight_line(self.function, _NUMPY)

    def scalar(self, x: float, y: float, t: float) -> tuple[float, ...]:
        """Fast path for one point: Python floats in, Python floats out."""
        try:
            return self._floats(x, y, t)
        except (ArithmeticError, ValueError):
            # math raises where C returns inf or NaN (1/0, log(-1), exp(1000)): NumPy
            # follows C, as CasADi does.
            return tuple(float(value) for value in self.array(x, y, t))

    def array(self, x, y, t) -> tuple[np.ndarray, ...]:
        x, y, t = np.broadcast_arrays(*(np.asarray(a, dtype=float) for a in (x, y, t)))
        with np.errstate(all="ignore"):
            values = self._arrays(x, y, t)
        return tuple(np.broadcast_to(np.asarray(v, dtype=float), x.shape).copy() for v in values)

    def __call__(self, x, y, t):
        if type(x) is float and type(y) is float and type(t) is float:
            return self.scalar(x, y, t)  # an ODE right-hand side's call: skip the rest
        if isinstance(x, float | int) and isinstance(y, float | int) and isinstance(t, float | int):
            return self.scalar(float(x), float(y), float(t))
        if B._is_casadi(x, y, t):
            return tuple(self.function(x, y, t))
        return self.array(x, y, t)


@dataclass(frozen=True)
class Expression:
    """Wind (u, v) given as formulas in x, y and optionally t.

    `u` and `v` are strings (or numbers) such as ``"exp(-x**2 - y**2 + 0.25)*y"``: numbers,
    the names x, y, t, pi, e, the operators + - * / ** and unary minus, and the functions
    exp, log, sqrt, sin, cos, tan, atan, atan2, sinh, cosh, tanh, abs, hypot, min, max.
    `key` names the entry in error messages (``wind.u``, ``wind.v``). `time_dependent` is
    True iff either formula mentions t.

    `velocity`, `gradient` and `velocity_and_gradient` (all six in one evaluation) take
    floats (fast path, floats out), NumPy arrays (broadcast together, arrays out) or
    CasADi symbols (expressions out). Where a formula is undefined (log of a negative
    number, division by zero) the result is NaN or infinite, as in CasADi, rather than an
    exception.
    """

    u: str
    v: str
    key: str = field(default="wind", compare=False, repr=False)
    time_dependent: bool = field(init=False, compare=False)
    _velocity: _Evaluator = field(init=False, repr=False, compare=False)
    _gradient: _Evaluator = field(init=False, repr=False, compare=False)
    _both: _Evaluator = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        x, y, t = (casadi.SX.sym(name) for name in "xyt")
        symbols = {"x": x, "y": y, "t": t}
        u, u_has_t = parse(self.u, f"{self.key}.u", symbols)
        v, v_has_t = parse(self.v, f"{self.key}.v", symbols)
        jac = casadi.jacobian(casadi.vertcat(u, v), casadi.vertcat(x, y))
        gradient = [jac[0, 0], jac[0, 1], jac[1, 0], jac[1, 1]]
        setattr_ = object.__setattr__  # the dataclass is frozen; these are derived once
        setattr_(self, "u", self.u if isinstance(self.u, str) else repr(float(self.u)))
        setattr_(self, "v", self.v if isinstance(self.v, str) else repr(float(self.v)))
        setattr_(self, "time_dependent", u_has_t or v_has_t)
        setattr_(self, "_velocity", _Evaluator("wind_velocity", [x, y, t], [u, v]))
        setattr_(self, "_gradient", _Evaluator("wind_gradient", [x, y, t], gradient))
        # One algorithm for all six: CasADi shares the subexpressions velocity and
        # gradient have in common (exp(−x² − y²) is computed once, not twice).
        setattr_(self, "_both", _Evaluator("wind_both", [x, y, t], [u, v, *gradient]))

    def __reduce__(self):
        """Pickle the formulas, not the compiled functions (for multiprocessing)."""
        return (type(self), (self.u, self.v, self.key))

    def velocity(self, x, y, t=0.0):
        """(u, v), m/s."""
        return self._velocity(x, y, t)

    def gradient(self, x, y, t=0.0):
        """(∂u/∂x, ∂u/∂y, ∂v/∂x, ∂v/∂y), 1/s."""
        return self._gradient(x, y, t)

    def velocity_and_gradient(self, x, y, t=0.0):
        """(u, v, ∂u/∂x, ∂u/∂y, ∂v/∂x, ∂v/∂y) in one evaluation."""
        return self._both(x, y, t)
