"""A straight line at constant speed, its heading and climb drawn per episode."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from controllers.typed_config import check_floats
from sim.targets.base import OpenLoopTarget, TargetError, Vector3, non_negative, positive


@dataclass(frozen=True)
class LineDistribution:
    """Speed ~ U[speed_min, speed_max] m/s; heading ~ U[-heading_max_deg, heading_max_deg] off the
    chaser's start view axis (+x, away from it); climb ~ U[-climb_max, climb_max] m/s."""

    speed_min: float = 1.0
    speed_max: float = 3.0
    heading_max_deg: float = 30.0
    climb_max: float = 0.3

    def __post_init__(self) -> None:
        check_floats(self)
        positive(self.speed_min, "parameters.speed_min", "m/s")
        if not self.speed_max >= self.speed_min:
            raise TargetError(f"parameters.speed_max={self.speed_max} is invalid: allowed >= speed_min "
                              f"({self.speed_min} m/s)")
        if not 0 <= self.heading_max_deg <= 180:
            raise TargetError(f"parameters.heading_max_deg={self.heading_max_deg} is invalid: allowed 0 to 180")
        non_negative(self.climb_max, "parameters.climb_max", "m/s")
        if not self.climb_max <= self.speed_min:  # else a slow draw's climb would exceed its speed
            raise TargetError(f"parameters.climb_max={self.climb_max} is invalid: allowed <= speed_min "
                              f"({self.speed_min} m/s)")


@dataclass(frozen=True)
class LineManeuver(OpenLoopTarget):
    name: ClassVar[str] = "line"
    Config: ClassVar[type[LineDistribution]] = LineDistribution

    direction: tuple[float, float, float]
    speed: float

    @classmethod
    def draw(cls, config: LineDistribution, rng: np.random.Generator) -> LineManeuver:
        speed = float(rng.uniform(config.speed_min, config.speed_max))
        heading = math.radians(float(rng.uniform(-config.heading_max_deg, config.heading_max_deg)))
        climb = float(rng.uniform(-config.climb_max, config.climb_max))
        horizontal = math.sqrt(max(speed * speed - climb * climb, 0.0))
        return cls((horizontal * math.cos(heading), horizontal * math.sin(heading), climb), speed)

    def velocity(self, t: float) -> Vector3:
        d = np.asarray(self.direction, dtype=np.float64)
        d = d / max(float(np.linalg.norm(d)), 1e-12) * self.speed
        return (float(d[0]), float(d[1]), float(d[2]))

    @property
    def max_speed(self) -> float:
        return abs(self.speed)

    def describe(self) -> dict[str, float | str]:
        dx, dy, _ = self.direction
        return {"speed": self.speed, "heading_deg": math.degrees(math.atan2(dy, dx)),
                "climb": self.velocity(0.0)[2]}
