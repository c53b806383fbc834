"""A wind on the sphere written as two formulas in lat, lon and t.

``LatLonExpression("20*cos(lat*pi/180)", "0")`` is the wind of the scenario key
``[wind] model = "expression"`` on the sphere. The formulas see the latitude `lat` and
the longitude `lon` in **degrees** (lon in (−180, 180]) and the time `t` in seconds
since the start, and give u (east) and v (north) in m/s. They are read by `formula`
(the same whitelist as the planar `wind.Expression`: never evaluated by Python), and
CasADi differentiates them exactly; the gradient is per radian, as the sphere-wind
protocol (`models.wind_sphere`) wants.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import ClassVar

import casadi

from .formula import Evaluator, Formula

VARIABLES = ("lat", "lon", "t")
EXAMPLE = "'10*cos(lat*pi/180)'"
MAY_USE = "a wind formula on the sphere may use lat, lon (degrees), t (s) and pi, e"


@dataclass(frozen=True)
class LatLonExpression:
    """Wind (u east, v north), m/s, as formulas in lat, lon (degrees) and t (s).

    The functions and operators are those of `flightopt.wind.Expression`. `velocity`,
    `gradient` and `velocity_and_gradient` take the latitude and longitude in radians
    (the protocol of every sphere wind) and accept floats, NumPy arrays or CasADi
    symbols.

    Examples
    --------
    >>> import flightopt
    >>> w = flightopt.wind.LatLonExpression("20*cos(lat*pi/180)", "0")
    >>> [round(c, 12) for c in w.velocity(0.0, 1.0)]
    [20.0, 0.0]
    """

    u: str
    v: str
    key: str = field(default="wind", compare=False, repr=False)
    time_dependent: bool = field(init=False, compare=False)
    _velocity: Evaluator = field(init=False, repr=False, compare=False)
    _gradient: Evaluator = field(init=False, repr=False, compare=False)
    _both: Evaluator = field(init=False, repr=False, compare=False)
    on_sphere: ClassVar[bool] = True

    def __post_init__(self) -> None:
        lat, lon, t = (casadi.SX.sym(name) for name in ("lat_rad", "lon_rad", "t"))
        formulas = [
            Formula(text, VARIABLES, key=f"{self.key}.{name}", example=EXAMPLE, may_use=MAY_USE)
            for name, text in (("u", self.u), ("v", self.v))
        ]
        degrees = 180.0 / math.pi
        u, v = (f.casadi(lat * degrees, lon * degrees, t) for f in formulas)
        jac = casadi.jacobian(casadi.vertcat(u, v), casadi.vertcat(lat, lon))
        gradient = [jac[0, 0], jac[0, 1], jac[1, 0], jac[1, 1]]
        setattr_ = object.__setattr__  # the dataclass is frozen; these are derived once
        setattr_(self, "u", self.u if isinstance(self.u, str) else repr(float(self.u)))
        setattr_(self, "v", self.v if isinstance(self.v, str) else repr(float(self.v)))
        setattr_(self, "time_dependent", any("t" in f.uses for f in formulas))
        setattr_(self, "_velocity", Evaluator("wind_velocity", [lat, lon, t], [u, v]))
        setattr_(self, "_gradient", Evaluator("wind_gradient", [lat, lon, t], gradient))
        setattr_(self, "_both", Evaluator("wind_both", [lat, lon, t], [u, v, *gradient]))

    def __reduce__(self):
        """Pickle the formulas, not the compiled functions (for multiprocessing)."""
        return (type(self), (self.u, self.v, self.key))

    def velocity(self, lat, lon, t=0.0):
        """(u, v), m/s."""
        return self._velocity(lat, lon, t)

    def gradient(self, lat, lon, t=0.0):
        """(∂u/∂φ, ∂u/∂λ, ∂v/∂φ, ∂v/∂λ), m/s per radian."""
        return self._gradient(lat, lon, t)

    def velocity_and_gradient(self, lat, lon, t=0.0):
        """All six in one evaluation."""
        if type(lat) is float and type(lon) is float and type(t) is float:
            return self._both.scalar(lat, lon, t)
        return self._both(lat, lon, t)
