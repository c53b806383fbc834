"""The comparison every verifier ends with: errors against their tolerances."""

from __future__ import annotations

from collections.abc import Mapping


def exceeded(errors: Mapping[str, float], tol: Mapping[str, float]) -> list[str]:
    """The checks whose error is not within its tolerance (NaN counts as exceeded)."""
    return [k for k in tol if not errors[k] <= tol[k]]


def describe(errors: Mapping[str, float], tol: Mapping[str, float], keys) -> str:
    """'altitude error 0.3 > 0.001; …' for the checks `keys`."""
    return "; ".join(f"{k.replace('_', ' ')} {errors[k]:.3g} > {tol[k]:.3g}" for k in keys)
