"""User formulas in named variables, parsed by the whitelist of `wind_expression`.

The text is never evaluated by Python: only numbers, the given variable names, pi and e,
the operators + - * / ** and the functions `wind_expression` lists are translated into
CasADi SX, which then differentiates exactly and evaluates on floats, arrays or symbols.
Used for path formulas in p (seed 003 §4) and radiation patterns in β (seed 003 eq. 2.1).
"""

from __future__ import annotations

import ast

import casadi

from ..errors import InvalidInputError
from .wind_expression import _CONSTANTS, _FUNCTIONS, MAX_LENGTH, _syntax_rule
from .wind_expression import _Translator as _WindTranslator


class _Translator(_WindTranslator):
    """The wind translator with another table of names."""

    def name(self, name: str) -> casadi.SX:
        if name in self.symbols:
            return self.symbols[name]
        if name in _CONSTANTS:
            return casadi.SX(_CONSTANTS[name])
        first = next(iter(self.symbols))
        if name in _FUNCTIONS:
            self.fail(f"{name!r} is a function: call it, as in {name}({first})")
        names = ", ".join([*self.symbols, "pi", "e"])
        self.fail(f"unknown name {name!r}; this formula may use {names}")


def parse(text: object, key: str, symbols: dict[str, casadi.SX], example: str) -> casadi.SX:
    """The SX expression of formula `text` in `symbols` (name → SX).

    Raises `InvalidInputError(key, rule, text)` for anything that is not such a formula;
    `example` is shown when the text is empty (e.g. "'10*cos(pi*p)'").
    """
    names = " and ".join(symbols)
    if isinstance(text, int | float) and not isinstance(text, bool):
        text = repr(float(text))
    if not isinstance(text, str):
        raise InvalidInputError(key, f"must be a formula in {names} (a string) or a number", text)
    if not text.strip():
        raise InvalidInputError(key, f"must be a formula in {names}, e.g. {example}", text)
    if len(text) > MAX_LENGTH:
        raise InvalidInputError(
            key, f"a formula may have at most {MAX_LENGTH} characters, this one has {len(text)}"
        )
    try:
        tree = ast.parse(text.strip(), mode="eval")
    except SyntaxError as exc:
        raise InvalidInputError(key, _syntax_rule(text.strip(), exc), text) from None
    except (ValueError, RecursionError, MemoryError):
        raise InvalidInputError(key, "is not a valid formula", text) from None
    try:
        return _Translator(key, text.strip(), symbols).translate(tree.body)
    except RecursionError:
        raise InvalidInputError(key, "is nested too deeply", text) from None
