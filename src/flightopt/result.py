"""One result type for every problem and every method.

Modelled on `scipy.integrate.solve_ivp`'s result: `success`, `status`, `message`, plus
the problem's named quantities (SI units), the trajectory and the verification.
"""

from __future__ import annotations

import enum
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field, replace

import numpy as np


class Status(enum.Enum):
    """What became of a solve. Only `SUCCESS` means the answer can be used."""

    SUCCESS = "success"
    """Solved, and the independent re-simulation confirmed the boundary conditions."""
    INFEASIBLE = "infeasible"
    """No admissible solution exists; `message` gives the physical reason."""
    VERIFICATION_FAILED = "verification-failed"
    """The solver returned an answer, but re-simulating its controls misses the target."""
    SOLVER_FAILED = "solver-failed"
    """The method did not converge; `message` says what to try."""
    UNVERIFIED = "unverified"
    """A raw solver answer that has not been through verification yet (internal)."""

    @property
    def exit_code(self) -> int:
        """The CLI's exit code for this status (2 is reserved for bad input)."""
        return {"success": 0, "infeasible": 3}.get(self.value, 4)


@dataclass(frozen=True)
class Trajectory:
    """Sampled time histories: `t` and named arrays of the same length (SI units)."""

    t: np.ndarray
    states: Mapping[str, np.ndarray]
    controls: Mapping[str, np.ndarray] = field(default_factory=dict)
    events: Mapping[str, float] = field(default_factory=dict)
    """Named instants, e.g. ``{"switch": t*}``."""
    costates: Mapping[str, np.ndarray] = field(default_factory=dict)
    """Costate estimates λ (H = L + λ·f, λ(T) = ∂φ/∂x) where the method gives them."""
    switching: Mapping[str, np.ndarray] = field(default_factory=dict)
    """Switching functions ∂H/∂u per control, from the costates."""

    def __getitem__(self, name: str) -> np.ndarray:
        if name == "t":
            return self.t
        if name in self.states:
            return self.states[name]
        return self.controls[name]


@dataclass(frozen=True)
class Verification:
    """Outcome of re-simulating a solution's controls with `solve_ivp`.

    `errors` are the boundary-condition misses (SI units), `tolerances` the limits they
    were held to; `passed` is true only when every error is within its tolerance.
    """

    passed: bool
    errors: Mapping[str, float]
    tolerances: Mapping[str, float]
    message: str
    method: str = "solve_ivp"
    trajectory: Trajectory | None = None


@dataclass(frozen=True)
class Result:
    """The answer to one problem by one method.

    `quantities` holds the problem's named results in SI units (for soft landing:
    ``switch_time``, ``final_time``, ``final_mass``, ``propellant_used``); they are also
    reachable as ``result["switch_time"]``. A result with ``status is Status.SUCCESS`` has
    always passed `verification`.
    """

    problem: str
    method: str
    status: Status
    message: str
    quantities: Mapping[str, float] = field(default_factory=dict)
    verification: Verification | None = None
    trajectory: Trajectory | None = None
    stats: Mapping[str, float] = field(default_factory=dict)
    """Solver statistics: iterations, function evaluations, wall time."""
    control_laws: Mapping[str, Callable] = field(default_factory=dict)
    """The solution's controls as functions of time (e.g. ``heading(t)`` in rad), which
    the verification re-simulates."""

    solution: object | None = None
    """The raw numerical solution where there is one (collocation: states, controls and
    costates at the collocation points, the problem it solved)."""

    def __post_init__(self) -> None:
        if self.status is Status.SUCCESS and not (self.verification and self.verification.passed):
            raise ValueError("a Result can be a success only with a passed verification")

    @property
    def success(self) -> bool:
        return self.status is Status.SUCCESS

    def __getitem__(self, name: str) -> float:
        return self.quantities[name]

    def with_verification(self, verification: Verification) -> Result:
        """This result after verification: a success only if verification passed."""
        status, message = self.status, self.message
        if status is Status.UNVERIFIED:
            if verification.passed:
                status = Status.SUCCESS
            else:
                status = Status.VERIFICATION_FAILED
                message = f"{message}; but {verification.message}"
        return replace(
            self,
            status=status,
            message=message,
            verification=verification,
            trajectory=verification.trajectory if self.trajectory is None else self.trajectory,
        )
