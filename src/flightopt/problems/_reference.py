"""Published values that a problem must reproduce, with their sources."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Reference:
    """One printed number: where it is printed, what it is, and to how many decimals.

    When the source is wrong, `corrected` holds the right value (to the same decimals)
    and `erratum` explains the mistake; the reproduction must then compute `corrected`
    and show by re-simulation that `printed` does not solve the problem.
    """

    source: str
    quantity: str
    printed: float
    decimals: int
    corrected: float | None = None
    erratum: str = ""
    approximate: str = ""
    """Set (to the reason) when the printed value is itself a numerical approximation
    (a collocation on a finite mesh): then agreement to fewer digits is expected, and
    the reproduction reports how many agree."""

    def digits_agreeing(self, value: float) -> int:
        """How many printed decimals `value` reproduces (0 … `decimals`)."""
        for d in range(self.decimals, -1, -1):
            if abs(value - self.printed) <= 0.5 * 10.0 ** (-d) * (1 + 1e-9):
                return d
        return 0

    @property
    def half_unit(self) -> float:
        """Half a unit in the last printed place: the agreement 'to the printed digits'."""
        return 0.5 * 10.0 ** (-self.decimals)

    def agrees(self, value: float, with_corrected: bool = False) -> bool:
        target = self.corrected if with_corrected else self.printed
        if target is None:
            return False
        # 1e-9 of a unit absorbs binary representation of the printed decimal.
        return abs(value - target) <= self.half_unit * (1 + 1e-9)


@dataclass(frozen=True)
class PublishedCase:
    """A problem instance printed in a source, with the values printed for it."""

    id: str
    title: str
    problem: object
    references: tuple[Reference, ...]
    example: str
    """The file in `examples/` that states this case as a scenario ("" if none)."""
    method: str = "auto"
    """The method that reproduces it (a published mesh value needs that transcription)."""
    options: tuple[tuple[str, object], ...] = ()
    """Solver options (name, value), e.g. the published mesh's ``intervals``."""
