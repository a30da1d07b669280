"""A figure-eight across the chaser's view: lateral ``V cos(w t)``, the other axis ``(V / 2) cos(2 w t)``.

Flown in the XY plane (the eight's second lobe axis is depth, along +x) or the YZ plane (up and
down, facing the camera), plus a slow forward drift; the target's position swings by ``2 V / w``
sideways and ``V / (2 w)`` along the other axis, about its start.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar, Literal

import numpy as np

from controllers.typed_config import check_floats
from sim.targets.base import OpenLoopTarget, TargetError, Vector3, positive


@dataclass(frozen=True)
class FigureEightDistribution:
    """Peak lateral speed ~ U[speed_min, speed_max] m/s, period ~ U[period_min, period_max] s,
    plane ``xy``, ``yz`` or ``either`` (50/50)."""

    speed_min: float = 1.5
    speed_max: float = 3.0
    period_min: float = 15.0
    period_max: float = 25.0
    plane: Literal["xy", "yz", "either"] = "either"
    forward_speed: float = 0.3

    def __post_init__(self) -> None:
        check_floats(self)
        positive(self.speed_min, "parameters.speed_min", "m/s")
        positive(self.period_min, "parameters.period_min", "s")
        for low, high in (("speed_min", "speed_max"), ("period_min", "period_max")):
            if not getattr(self, high) >= getattr(self, low):
                raise TargetError(f"parameters.{high}={getattr(self, high)} is invalid: allowed >= {low} "
                                  f"({getattr(self, low)})")
        if self.plane not in ("xy", "yz", "either"):
            raise TargetError(f"parameters.plane={self.plane!r} is invalid: allowed 'xy', 'yz' or 'either'")


@dataclass(frozen=True)
class FigureEight(OpenLoopTarget):
    name: ClassVar[str] = "figure_eight"
    Config: ClassVar[type[FigureEightDistribution]] = FigureEightDistribution

    speed: float
    period: float
    plane: Literal["xy", "yz"]
    forward_speed: float = 0.3

    @classmethod
    def draw(cls, config: FigureEightDistribution, rng: np.random.Generator) -> FigureEight:
        speed = float(rng.uniform(config.speed_min, config.speed_max))
        period = float(rng.uniform(config.period_min, config.period_max))
        plane: Literal["xy", "yz"] = ("xy" if rng.uniform() < 0.5 else "yz") if config.plane == "either" \
            else config.plane
        return cls(speed, period, plane, config.forward_speed)

    def velocity(self, t: float) -> Vector3:
        w = 2.0 * math.pi / self.period
        lateral, other = self.speed * math.cos(w * t), 0.5 * self.speed * math.cos(2.0 * w * t)
        if self.plane == "xy":
            return (self.forward_speed + other, lateral, 0.0)
        return (self.forward_speed, lateral, other)

    @property
    def max_speed(self) -> float:
        return math.hypot(self.speed, 0.5 * self.speed) + self.forward_speed
