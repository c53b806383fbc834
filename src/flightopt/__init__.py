"""flightopt: optimal trajectories of flying vehicles, every answer verified.

>>> import flightopt
>>> p = flightopt.SoftLanding(
...     vehicle=flightopt.Vehicle(mass=1.0, exhaust_velocity=1200.0, max_mass_flow=0.01),
...     initial=flightopt.InitialState(altitude=5000.0, velocity=0.0),
... )
>>> r = flightopt.solve(p)
>>> r.success, round(r["switch_time"], 4), round(r["final_time"], 4)
(True, 17.2635, 51.7701)
"""

from ._version import __version__
from .api import solve
from .errors import FlightoptError, InvalidInputError, UnknownMethodError
from .problems import (
    Constraint,
    Environment,
    Goddard,
    InitialState,
    MaxRange,
    OptimalControlProblem,
    Phase,
    Point,
    SoftLanding,
    Vehicle,
    Zermelo,
)
from .result import Result, Status, Trajectory, Verification

__all__ = [
    "Constraint",
    "Environment",
    "FlightoptError",
    "Goddard",
    "InitialState",
    "InvalidInputError",
    "MaxRange",
    "OptimalControlProblem",
    "Phase",
    "Point",
    "Result",
    "SoftLanding",
    "Status",
    "Trajectory",
    "UnknownMethodError",
    "Vehicle",
    "Verification",
    "Zermelo",
    "__version__",
    "solve",
]
