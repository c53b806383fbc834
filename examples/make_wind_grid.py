"""Generate examples/wind_grid_vortex.nc, the example wind grid (a generated file: edit
this script, not the file, and run it again to regenerate).

    python examples/make_wind_grid.py [OUTPUT.nc]

The field is a smooth relative of the Rankine vortex (the Scully or Vatistas n = 1
vortex, a common model of a real vortex core) centred at the origin, with circulation
Γ = 2π m²/s and core radius r_c = 1 m: the tangential speed Γ r / (2π (r_c² + r²))
rises like solid-body rotation inside the core, peaks at 0.5 m/s at r = r_c and falls
off like 1/r outside, with no kink in its gradient (the Rankine vortex's gradient
jumps at r = r_c, which a spline would smear). It is sampled on 41 × 41 points covering
x, y ∈ [−4, 4] m (spacing 0.2 m) and written as NetCDF-3 (about 28 kB).

tests/test_wind.py checks that the file loads and equals what `build()` makes.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

from flightopt.io.wind_netcdf import grid_dataset
from flightopt.models.wind_expression import Expression
from flightopt.models.wind_grid import Grid

OUTPUT = Path(__file__).resolve().parent / "wind_grid_vortex.nc"

FIELD = Expression("-y / (1 + x**2 + y**2)", "x / (1 + x**2 + y**2)")
"""u = −Γ/(2π) · y/(r_c² + r²), v = Γ/(2π) · x/(r_c² + r²) with Γ = 2π, r_c = 1."""

X = np.linspace(-4.0, 4.0, 41)
Y = np.linspace(-4.0, 4.0, 41)


def build() -> Grid:
    """The example grid, sampled from `FIELD`."""
    return Grid.from_field(FIELD, X, Y)


def main(argv: list[str]) -> int:
    path = Path(argv[0]) if argv else OUTPUT
    grid_dataset(build()).to_netcdf(path, engine="scipy", format="NETCDF3_64BIT")
    print(f"wrote {path} ({path.stat().st_size} bytes)")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
