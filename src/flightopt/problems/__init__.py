"""Problem definitions: frozen, validated dataclasses that carry their published cases."""

from ._reference import PublishedCase, Reference
from .aircraft import Aircraft, AircraftClimb, FlightState
from .descent import DescentStart, LandingSite, PoweredDescent
from .evasion import Evasion
from .evasion_path import FormulaPath, PolarFormulaPath, TablePath
from .goddard import Goddard
from .landing import Environment, InitialState, SoftLanding, Vehicle
from .max_range import MaxRange
from .obstacles import Circle, Polygon
from .ocp import Constraint, OptimalControlProblem, Phase
from .vertical_ascent import VerticalAscent
from .zermelo import Point, Zermelo
from .zermelo_sphere import LatLon, ZermeloSphere

__all__ = [
    "Aircraft",
    "AircraftClimb",
    "Circle",
    "Constraint",
    "DescentStart",
    "Environment",
    "Evasion",
    "FlightState",
    "FormulaPath",
    "Goddard",
    "InitialState",
    "LandingSite",
    "LatLon",
    "MaxRange",
    "OptimalControlProblem",
    "Phase",
    "Point",
    "PolarFormulaPath",
    "Polygon",
    "PoweredDescent",
    "PublishedCase",
    "Reference",
    "SoftLanding",
    "TablePath",
    "Vehicle",
    "VerticalAscent",
    "Zermelo",
    "ZermeloSphere",
]
