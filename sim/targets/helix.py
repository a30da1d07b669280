"""A climbing helix: a circle flown while climbing at a constant rate."""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from sim.targets.base import TargetError, non_negative
from sim.targets.circle import CircleDistribution, CircleManeuver


@dataclass(frozen=True)
class HelixDistribution(CircleDistribution):
    """A circle's draw (``CircleDistribution``) and a climb rate ~ U[climb_min, climb_max] m/s."""

    climb_min: float = 0.3
    climb_max: float = 1.0

    def __post_init__(self) -> None:
        super().__post_init__()  # checks every field is a finite number
        non_negative(self.climb_min, "parameters.climb_min", "m/s")
        if not self.climb_max >= self.climb_min:
            raise TargetError(f"parameters.climb_max={self.climb_max} is invalid: allowed >= climb_min "
                              f"({self.climb_min} m/s)")


@dataclass(frozen=True)
class Helix(CircleManeuver):
    name: ClassVar[str] = "helix"
    Config: ClassVar[type[HelixDistribution]] = HelixDistribution  # type: ignore[assignment]

    @classmethod
    def draw(cls, config: CircleDistribution, rng: np.random.Generator) -> Helix:
        assert isinstance(config, HelixDistribution)
        circle = CircleManeuver.draw(config, rng)
        return cls(circle.speed, circle.radius, float(rng.uniform(config.climb_min, config.climb_max)))
