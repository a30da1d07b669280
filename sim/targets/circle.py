"""A horizontal circle (a helix with ``climb``): constant speed, turning at ``speed / radius``."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from controllers.typed_config import check_floats
from sim.targets.base import OpenLoopTarget, TargetError, Vector3, positive


@dataclass(frozen=True)
class CircleDistribution:
    """Speed ~ U[speed_min, speed_max] m/s, radius ~ U[radius_min, radius_max] m, turning left or
    right 50/50; the target starts flying away from the chaser (+x)."""

    speed_min: float = 1.5
    speed_max: float = 3.0
    radius_min: float = 8.0
    radius_max: float = 15.0

    def __post_init__(self) -> None:
        check_floats(self)
        positive(self.speed_min, "parameters.speed_min", "m/s")
        positive(self.radius_min, "parameters.radius_min", "m")
        for low, high, unit in (("speed_min", "speed_max", "m/s"), ("radius_min", "radius_max", "m")):
            if not getattr(self, high) >= getattr(self, low):
                raise TargetError(f"parameters.{high}={getattr(self, high)} is invalid: allowed >= {low} "
                                  f"({getattr(self, low)} {unit})")


@dataclass(frozen=True)
class CircleManeuver(OpenLoopTarget):
    """Counter-clockwise for radius > 0, clockwise for radius < 0."""

    name: ClassVar[str] = "circle"
    Config: ClassVar[type[CircleDistribution]] = CircleDistribution

    speed: float
    radius: float
    climb: float = 0.0

    def __post_init__(self) -> None:
        if not (math.isfinite(self.radius) and self.radius != 0):
            raise TargetError(f"maneuver radius={self.radius} is invalid: allowed a finite value other than 0 m")

    @classmethod
    def draw(cls, config: CircleDistribution, rng: np.random.Generator) -> CircleManeuver:
        speed = float(rng.uniform(config.speed_min, config.speed_max))
        radius = float(rng.uniform(config.radius_min, config.radius_max))
        return cls(speed, radius if rng.uniform() < 0.5 else -radius)

    def velocity(self, t: float) -> Vector3:
        w = self.speed / self.radius
        return (self.speed * math.cos(w * t), self.speed * math.sin(w * t), self.climb)

    @property
    def max_speed(self) -> float:
        return math.hypot(self.speed, self.climb)
