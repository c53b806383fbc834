"""Physics as pure functions of arrays (NumPy or CasADi symbols): no state, no I/O."""

from . import drag, gravity, rocket

__all__ = ["drag", "gravity", "rocket"]
