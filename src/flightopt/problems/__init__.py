"""Problem definitions: frozen, validated dataclasses that carry their published cases."""

from ._reference import PublishedCase, Reference
from .landing import Environment, InitialState, SoftLanding, Vehicle

__all__ = ["Environment", "InitialState", "PublishedCase", "Reference", "SoftLanding", "Vehicle"]
