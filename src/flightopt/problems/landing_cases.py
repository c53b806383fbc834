"""The soft-landing cases published in the seeds (MODELS.md §2), with their printed values.

Seed 001: Moravec, "Systems with variable mass", bachelor thesis, BUT Brno 2011, §4.1–4.3.
Seed 002: Resl, "Flight dynamics", bachelor thesis, BUT Brno 2016, §4.1.1–4.1.3.
"""

from __future__ import annotations

from ._reference import PublishedCase, Reference
from .landing import Environment, InitialState, SoftLanding, Vehicle

MORAVEC = "Moravec 2011 (seed 001)"
RESL = "Resl 2016 (seed 002)"

_C10_ERRATUM = (
    "seed 001 §4.2 prints the integration constant c10 = αk/m0·(t*)² + y0 (eq. 4.15); it "
    "must be αk/(2m0)·(t*)² + y0, and the printed times follow from the wrong constant"
)


def _landing(m0, k, alpha, H, constant_mass, drag=0.0) -> SoftLanding:
    """A seed case: from rest at altitude H, g = 9.81 m/s², drag R·v² (R = `drag`)."""
    return SoftLanding(
        vehicle=Vehicle(
            mass=m0, exhaust_velocity=k, max_mass_flow=alpha, constant_mass=constant_mass
        ),
        initial=InitialState(altitude=H, velocity=0.0),
        environment=Environment(gravity=9.81, drag_coefficient=drag),
    )


def _moravec(constant_mass: bool, drag: float = 0.0) -> SoftLanding:
    """Seed 001 Tab. 4.1–4.3: m0 = 1 kg, k = 1200 m/s, α = 0.01 kg/s, H = 5000 m."""
    return _landing(1.0, 1200.0, 0.01, 5000.0, constant_mass, drag)


def _resl(constant_mass: bool, drag: float = 0.0) -> SoftLanding:
    """Seed 002 Tab. 4.1–4.3: m0 = 1000 kg, u = 1000 m/s, K = 50 kg/s, H = 11000 m."""
    return _landing(1000.0, 1000.0, 50.0, 11000.0, constant_mass, drag)


def _times(source, switch, final, correct_switch=None, correct_final=None, why=""):
    """References for the printed (t*, T), 4 decimals, with corrections if erratic."""
    return (
        Reference(source, "switch_time", switch, 4, correct_switch, why),
        Reference(source, "final_time", final, 4, correct_final, why),
    )


CASES: tuple[PublishedCase, ...] = (
    PublishedCase(
        "moravec2011_tab4_1",
        "variable mass, no atmosphere",
        _moravec(False),
        _times(f"{MORAVEC}, Tab. 4.1", 17.2635, 51.7701),
        "soft_landing_moravec_variable.toml",
    ),
    PublishedCase(
        "moravec2011_tab4_2",
        "constant mass, no atmosphere",
        _moravec(True),
        _times(
            f"{MORAVEC}, Tab. 4.2",
            15.4758,
            84.7991,
            correct_switch=13.6395,
            correct_final=74.7367,
            why=_C10_ERRATUM,
        ),
        "soft_landing_moravec_constant.toml",
    ),
    PublishedCase(
        "moravec2011_tab4_3",
        "constant mass, drag R·v², R = 1e-4 kg/m",
        _moravec(True, 1e-4),
        _times(f"{MORAVEC}, Tab. 4.3", 17.0561, 71.2611),
        "soft_landing_moravec_drag.toml",
    ),
    PublishedCase(
        "resl2016_tab4_1",
        "constant mass, no atmosphere",
        _resl(True),
        _times(f"{RESL}, Tab. 4.1", 42.4571, 52.8205),
        "soft_landing_resl_constant.toml",
    ),
    PublishedCase(
        "resl2016_tab4_2",
        "variable mass, no atmosphere",
        _resl(False),
        _times(f"{RESL}, Tab. 4.2", 43.2228, 51.1089),
        "soft_landing_resl_variable.toml",
    ),
    PublishedCase(
        "resl2016_tab4_3",
        "constant mass, drag γ·v², γ = 0.03 kg/m",
        _resl(True, 0.03),
        _times(f"{RESL}, Tab. 4.3", 45.7007, 54.7140),
        "soft_landing_resl_drag.toml",
    ),
)
