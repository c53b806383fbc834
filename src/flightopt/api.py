"""`solve`: the one entry point, a solver answer that has passed its verification."""

from __future__ import annotations

import numpy as np

from . import solvers, verification
from .result import Result, Status


def solve(problem, method: str = "auto", **options) -> Result:
    """Solve `problem` and verify the answer by independent re-simulation.

    `method` is ``"auto"`` (the exact closed form where one applies, else a numerical
    method) or a method name (for soft landing: ``"closed-form"``, ``"shooting"``). The
    result's `status` is ``SUCCESS`` only if the re-simulation of its controls meets the
    boundary conditions; otherwise `message` says why. Raises `UnknownMethodError` for a
    method that does not exist or does not apply to the problem.

    Collocation methods (``"collocation"`` = ``"hermite-simpson"``, ``"radau"``,
    ``"trapezoidal"``) take options: ``intervals`` (per phase, default 50), ``refine``
    (refine a bang-bang or singular structure with free switching times, default True),
    ``guess`` (an earlier result: warm start) and ``tolerance`` (of the verification,
    relative, default 1e-6).
    """
    # Floating-point warnings (overflow on a rejected trial step, NaN in an extreme trial
    # flight) are not the user's business: what counts is the status, and a success has
    # passed the re-simulation.
    with np.errstate(all="ignore"):
        raw = solvers.run(problem, method, **options)
        if raw.status is not Status.UNVERIFIED:
            return raw
        return raw.with_verification(verification.verify(problem, raw))
