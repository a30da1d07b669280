"""A smooth random velocity: knots drawn every ``knot_dt`` seconds, cosine-interpolated between."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from controllers.typed_config import check_floats
from sim.targets.base import OpenLoopTarget, Vector3, non_negative, positive


@dataclass(frozen=True)
class RandomDistribution:
    """Knot velocities ~ N(0, speed) per axis (vertical times ``vertical_scale``) plus ``forward_speed``
    along +x, one every ``knot_dt`` s over ``duration`` s (the velocity holds after it); the first
    knot is the forward speed alone, so the target starts in view."""

    speed: float = 2.0
    knot_dt: float = 3.0
    vertical_scale: float = 0.3
    forward_speed: float = 0.5
    duration: float = 110.0

    def __post_init__(self) -> None:
        check_floats(self)
        non_negative(self.speed, "parameters.speed", "m/s")
        positive(self.knot_dt, "parameters.knot_dt", "s")
        non_negative(self.vertical_scale, "parameters.vertical_scale", "")
        positive(self.duration, "parameters.duration", "s")


@dataclass(frozen=True)
class RandomManeuver(OpenLoopTarget):
    name: ClassVar[str] = "smooth_random"
    Config: ClassVar[type[RandomDistribution]] = RandomDistribution

    knots: tuple[tuple[float, float, float], ...]
    knot_dt: float

    @classmethod
    def draw(cls, config: RandomDistribution, rng: np.random.Generator) -> RandomManeuver:
        knots = cls.random_knots(rng, config.duration, config.speed, config.knot_dt, config.vertical_scale)
        forward = ((config.forward_speed, 0.0, 0.0), *((x + config.forward_speed, y, z) for x, y, z in knots[1:]))
        return cls(forward, config.knot_dt)

    @classmethod
    def random_knots(cls, rng: np.random.Generator, duration: float, speed: float, knot_dt: float,
                     vertical_scale: float) -> tuple[tuple[float, float, float], ...]:
        n = math.ceil(duration / knot_dt) + 2
        vel = rng.normal(0.0, speed, size=(n, 3)) * np.array([1.0, 1.0, vertical_scale])
        return tuple((float(row[0]), float(row[1]), float(row[2])) for row in vel)

    @classmethod
    def sample(cls, rng: np.random.Generator, duration: float, speed: float = 2.0, knot_dt: float = 3.0,
               vertical_scale: float = 0.3) -> RandomManeuver:
        """Knots ~ N(0, speed) from the first one on (the image datasets' draw)."""
        return cls(cls.random_knots(rng, duration, speed, knot_dt, vertical_scale), knot_dt)

    def velocity(self, t: float) -> Vector3:
        k = min(int(t // self.knot_dt), len(self.knots) - 2)
        s = min(max(t / self.knot_dt - k, 0.0), 1.0)
        w = 0.5 - 0.5 * math.cos(math.pi * s)
        a, b = self.knots[k], self.knots[k + 1]
        return (a[0] + w * (b[0] - a[0]), a[1] + w * (b[1] - a[1]), a[2] + w * (b[2] - a[2]))

    @property
    def max_speed(self) -> float:
        return max(math.sqrt(x * x + y * y + z * z) for x, y, z in self.knots)

    def describe(self) -> dict[str, float | str]:
        return {"knot_dt": self.knot_dt, "knots": float(len(self.knots))}
