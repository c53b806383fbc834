"""Problem definitions: frozen, validated dataclasses that carry their published cases."""

from ._reference import PublishedCase, Reference
from .goddard import Goddard
from .landing import Environment, InitialState, SoftLanding, Vehicle
from .max_range import MaxRange
from .ocp import Constraint, OptimalControlProblem, Phase
from .zermelo import Point, Zermelo

__all__ = [
    "Constraint",
    "Environment",
    "Goddard",
    "InitialState",
    "MaxRange",
    "OptimalControlProblem",
    "Phase",
    "Point",
    "PublishedCase",
    "Reference",
    "SoftLanding",
    "Vehicle",
    "Zermelo",
]
