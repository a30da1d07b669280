"""An evasive target: it knows where the chaser is and flies across the chaser's line of sight and away.

Each command points the target's velocity along ``2 a c + u`` (normalized, times ``max_speed``), with
``u`` the unit line of sight from the chaser to the target, ``c`` the direction across it (horizontal,
tilted up or down by ``vertical``) on the side the target has chosen, and ``a`` the aggressiveness:
0 flies straight away, 1 mostly across. The side flips at times drawn per episode. The command moves
from the target's current velocity by at most ``max_accel`` times ``response`` seconds, and its speed
never exceeds ``max_speed``, so the target's acceleration and speed stay within its limits; below
``min_altitude`` it climbs.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from controllers.typed_config import check_floats
from sim.targets.base import BodyState, Target, TargetError, Vector3, non_negative, positive


@dataclass(frozen=True)
class EvasiveDistribution:
    """The target's limits and aggressiveness, and the side flips: every U[switch_min, switch_max] s
    over ``duration`` s, the first side and each segment's vertical sign 50/50."""

    max_speed: float = 3.0
    max_accel: float = 2.0
    aggressiveness: float = 0.5
    vertical: float = 0.3
    switch_min: float = 4.0
    switch_max: float = 10.0
    min_altitude: float = 10.0
    response: float = 0.5
    duration: float = 110.0

    def __post_init__(self) -> None:
        check_floats(self)
        positive(self.max_speed, "parameters.max_speed", "m/s")
        positive(self.max_accel, "parameters.max_accel", "m/s^2")
        if not 0 <= self.aggressiveness <= 1:
            raise TargetError(f"parameters.aggressiveness={self.aggressiveness} is invalid: allowed 0 to 1")
        non_negative(self.vertical, "parameters.vertical", "")
        positive(self.switch_min, "parameters.switch_min", "s")
        if not self.switch_max >= self.switch_min:
            raise TargetError(f"parameters.switch_max={self.switch_max} is invalid: allowed >= switch_min "
                              f"({self.switch_min} s)")
        positive(self.response, "parameters.response", "s")
        positive(self.duration, "parameters.duration", "s")


def _unit(v: np.ndarray) -> np.ndarray:
    n = float(np.linalg.norm(v))
    return v / n if n > 1e-9 else v * 0.0


@dataclass(frozen=True)
class Evasive(Target):
    name: ClassVar[str] = "evasive"
    Config: ClassVar[type[EvasiveDistribution]] = EvasiveDistribution

    top_speed: float
    max_accel: float
    aggressiveness: float
    vertical: float
    min_altitude: float
    response: float
    switches: tuple[float, ...]  # times (s) at which segment k + 1 starts
    sides: tuple[float, ...]  # +1 left of the line of sight, -1 right, per segment
    ups: tuple[float, ...]  # +1 up, -1 down, per segment

    @classmethod
    def draw(cls, config: EvasiveDistribution, rng: np.random.Generator) -> Evasive:
        times: list[float] = []
        t = 0.0
        while t < config.duration:
            t += float(rng.uniform(config.switch_min, config.switch_max))
            times.append(t)
        first = 1.0 if rng.uniform() < 0.5 else -1.0
        sides = tuple(first * (-1.0) ** k for k in range(len(times) + 1))
        ups = tuple(1.0 if u < 0.5 else -1.0 for u in rng.uniform(size=len(times) + 1))
        return cls(config.max_speed, config.max_accel, config.aggressiveness, config.vertical,
                   config.min_altitude, config.response, tuple(times), sides, ups)

    def _segment(self, t: float) -> int:
        return int(np.searchsorted(self.switches, t, side="right"))

    def command(self, t: float, own: BodyState, chaser: BodyState) -> Vector3:
        k = self._segment(t)
        los = _unit(np.subtract(own.position, chaser.position))
        across = _unit(np.array([-los[1], los[0], 0.0]))
        if not across.any():  # straight above or below the chaser: any horizontal direction is across
            across = np.array([0.0, 1.0, 0.0])
        up = _unit(np.cross(los, across))
        cross = _unit(self.sides[k] * across + self.vertical * self.ups[k] * up)
        desired = self.top_speed * _unit(2.0 * self.aggressiveness * cross + los)
        if own.position[2] < self.min_altitude:
            desired[2] = max(desired[2], 0.5 * self.top_speed)
        v = np.asarray(own.velocity, dtype=np.float64)
        step = desired - v
        reach = self.max_accel * self.response
        norm = float(np.linalg.norm(step))
        if norm > reach:
            step *= reach / norm
        out = v + step
        speed = float(np.linalg.norm(out))
        if speed > self.top_speed:
            out *= self.top_speed / speed
        return (float(out[0]), float(out[1]), float(out[2]))

    @property
    def max_speed(self) -> float:
        return self.top_speed

    def describe(self) -> dict[str, float | str]:
        return {"max_speed": self.top_speed, "max_accel": self.max_accel, "aggressiveness": self.aggressiveness,
                "switches": float(len(self.switches))}
