"""The numbers a collocation solve produced, with interpolants in absolute time."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

from . import transcription


@dataclass(frozen=True)
class PhaseSolution:
    name: str
    start: float
    duration: float
    states: tuple[str, ...]
    controls: tuple[str, ...]
    scheme: transcription.Scheme
    X: np.ndarray
    """States at the scheme's state points, shape (points, states)."""
    U: np.ndarray
    """Controls at the evaluation points, shape (points, controls)."""
    costate_t: np.ndarray
    costates: np.ndarray
    """Costate estimates λ (H = L + λ·f convention) at `costate_t`, shape (n, states)."""

    @property
    def end(self) -> float:
        return self.start + self.duration

    @property
    def t(self) -> np.ndarray:
        return self.start + self.duration * self.scheme.tau

    @property
    def t_control(self) -> np.ndarray:
        return self.start + self.duration * self.scheme.control_tau

    def _tau(self, t):
        d = self.duration if self.duration > 0 else 1.0
        return np.clip((np.asarray(t, float) - self.start) / d, 0.0, 1.0)

    def state(self, t) -> np.ndarray:
        sch = self.scheme
        return transcription.interpolate(sch.tau, self.X, sch.state_groups, self._tau(t))

    def control(self, t) -> np.ndarray:
        sch = self.scheme
        if not self.controls:
            return np.zeros((*np.shape(np.atleast_1d(t)), 0))
        return transcription.interpolate(sch.control_tau, self.U, sch.control_groups, self._tau(t))

    def costate(self, t) -> np.ndarray:
        out = np.empty((*np.shape(np.atleast_1d(t)), len(self.states)))
        for i in range(len(self.states)):
            out[:, i] = np.interp(t, self.costate_t, self.costates[:, i])
        return out


@dataclass(frozen=True)
class Solution:
    problem: object
    """The `OptimalControlProblem` that was solved."""
    phases: tuple[PhaseSolution, ...]
    parameters: Mapping[str, float]
    objective: float
    """The cost with the user's sign (a maximised quantity is positive)."""
    ipopt_status: str
    iterations: int
    stats: Mapping[str, float] = field(default_factory=dict)
    tolerance: float = 1e-6
    """The relative tolerance its verification holds it to."""

    @property
    def final_time(self) -> float:
        return self.phases[-1].end

    def phase_at(self, t: float) -> PhaseSolution:
        for ph in self.phases:
            if t <= ph.end:
                return ph
        return self.phases[-1]

    def final_state(self, name: str) -> float:
        ph = self.phases[-1]
        return float(ph.X[-1, ph.states.index(name)])

    def initial_state(self, name: str) -> float:
        ph = self.phases[0]
        return float(ph.X[0, ph.states.index(name)])

    def sample(self, per_phase: int = 200):
        """(t, states, controls, costates) sampled densely, phase after phase."""
        ts, xs, us, ls = [], [], [], []
        for ph in self.phases:
            t = np.linspace(ph.start, ph.end, per_phase)
            ts.append(t)
            xs.append({n: ph.state(t)[:, i] for i, n in enumerate(ph.states)})
            us.append({n: ph.control(t)[:, i] for i, n in enumerate(ph.controls)})
            ls.append({n: ph.costate(t)[:, i] for i, n in enumerate(ph.states)})
        return ts, xs, us, ls
