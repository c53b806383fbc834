"""The exponential (isothermal) atmosphere: ρ(h) = ρ0 e^{−h/H}.

This is the density law behind the seeds' drag factor e^{−βh} (seed 001 eq. 3.1, with
β = 1/H) and the atmosphere of the aircraft climb (seed 001 §5, "Letadlo"). ρ0 is the
ISA sea-level density, 1.225 kg/m³; H = 8.5 km is the usual textbook scale height
(R T/g of air at 290 K is 8.49 km). It is a model, not the standard atmosphere: against
the ISA tables it gives 2.0 % less density at 1 km, 7.6 % less at 5 km and 8.6 % less at
10 km (ISA: 1.1117, 0.7364, 0.4135 kg/m³; here 1.0890, 0.6803, 0.3777).

All functions take NumPy arrays or CasADi symbols (h in m).
"""

from __future__ import annotations

import math

from . import _backend as B

SEA_LEVEL_DENSITY = 1.225
"""ρ0, kg/m³ (International Standard Atmosphere at sea level)."""
SCALE_HEIGHT = 8500.0
"""H, m: the altitude over which the density falls by the factor e."""


def density_ratio(h, scale_height=SCALE_HEIGHT):
    """σ = ρ/ρ0 = e^{−h/H} (dimensionless)."""
    return B.exp(-h / scale_height)


def density(h, rho0=SEA_LEVEL_DENSITY, scale_height=SCALE_HEIGHT):
    """ρ(h) = ρ0 e^{−h/H}, kg/m³."""
    return rho0 * density_ratio(h, scale_height)


def altitude_of_density_ratio(sigma: float, scale_height: float = SCALE_HEIGHT) -> float:
    """The altitude (m) at which ρ/ρ0 = σ (σ > 0): h = −H ln σ. Plain floats only."""
    return -scale_height * math.log(sigma)
