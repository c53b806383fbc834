"""User formulas in named variables, parsed by the whitelist of `wind_expression`.

The text is never evaluated by Python: only numbers, the given variable names, pi and e,
the operators + - * / ** and the functions `wind_expression` lists are translated into
CasADi SX, which then differentiates exactly and evaluates on floats, arrays or symbols.
Used for path formulas in p (seed 003 §4) and radiation patterns in β (seed 003 eq. 2.1).
"""

from __future__ import annotations

import casadi

from .wind_expression import _CONSTANTS, _FUNCTIONS, syntax_tree, translate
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
    kind = "in " + " and ".join(symbols)
    text, tree = syntax_tree(text, key, kind, example)
    return translate(_Translator, key, text, tree, symbols)
