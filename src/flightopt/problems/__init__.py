"""Problem definitions: frozen, validated dataclasses that carry their published cases."""

from ._reference import PublishedCase, Reference
from .landing import Environment, InitialState, SoftLanding, Vehicle
from .zermelo import Point, Zermelo

__all__ = [
    "Environment",
    "InitialState",
    "Point",
    "PublishedCase",
    "Reference",
    "SoftLanding",
    "Vehicle",
    "Zermelo",
]
