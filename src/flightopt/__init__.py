"""flightopt: optimal trajectories of flying vehicles, every answer verified.

>>> import flightopt
>>> p = flightopt.SoftLanding(
...     vehicle=flightopt.Vehicle(mass=1.0, exhaust_velocity=1200.0, max_mass_flow=0.01),
...     initial=flightopt.InitialState(altitude=5000.0, velocity=0.0),
... )
>>> r = flightopt.solve(p)
>>> r.success, round(r["switch_time"], 4), round(r["final_time"], 4)
(True, 17.2635, 51.7701)

The public API is what this module exports (`__all__`): `solve`, the problem classes,
`OptimalControlProblem` and its parts, `Result` and its parts, the errors, and the wind
fields as `flightopt.wind`; with them `flightopt.kinds` (the problem kinds and their
methods) and `flightopt.io.scenario` (scenario files). Every other module is internal:
it may move or change between releases, and scripts should not import it.
"""

from ._version import __version__
from .api import solve
from .errors import FlightoptError, InvalidInputError, UnknownMethodError
from .models import wind
from .problems import (
    Aircraft,
    AircraftClimb,
    Circle,
    Constraint,
    DescentStart,
    Environment,
    Evasion,
    FlightState,
    FormulaPath,
    Goddard,
    InitialState,
    LandingSite,
    LatLon,
    MaxRange,
    OptimalControlProblem,
    Phase,
    Point,
    PolarFormulaPath,
    Polygon,
    PoweredDescent,
    SoftLanding,
    TablePath,
    Vehicle,
    VerticalAscent,
    Zermelo,
    ZermeloSphere,
)
from .result import Result, Status, Trajectory, Verification

__all__ = [
    "Aircraft",
    "AircraftClimb",
    "Circle",
    "Constraint",
    "DescentStart",
    "Environment",
    "Evasion",
    "FlightState",
    "FlightoptError",
    "FormulaPath",
    "Goddard",
    "InitialState",
    "InvalidInputError",
    "LandingSite",
    "LatLon",
    "MaxRange",
    "OptimalControlProblem",
    "Phase",
    "Point",
    "PolarFormulaPath",
    "Polygon",
    "PoweredDescent",
    "Result",
    "SoftLanding",
    "Status",
    "TablePath",
    "Trajectory",
    "UnknownMethodError",
    "Vehicle",
    "Verification",
    "VerticalAscent",
    "Zermelo",
    "ZermeloSphere",
    "__version__",
    "solve",
    "wind",
]
