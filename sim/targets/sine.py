"""The paper's sine maneuver and its distribution of amplitude, frequency and plane.

The target flies ``v_x = 0.5`` forward and ``A sin(2 pi f t)`` laterally (XY plane) or vertically
(YZ plane). Clipping (documented physical range): ``f`` is clipped to [0.05, 0.25] Hz and ``A`` to
[mu_A - 3 sigma_A, mu_A + 3 sigma_A]. A negative amplitude is a mirrored maneuver (XY: to the other
side first; YZ: down first), kept as drawn, so low_amp's A ~ N(1, 1) is not turned into straight
lines. A YZ target's altitude swings by ``2 A / (2 pi f)`` on one side of its start; the 0.05 Hz
floor bounds the strongest high_amp climb (13 m/s) to 83 m and the deepest dive (low_amp,
A = -2 m/s) to 13 m, under the 50 m start altitude. 0.25 Hz is the nominal mean plus 3 sigma.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar, Literal

import numpy as np

from controllers.typed_config import check_floats
from sim.targets.base import OpenLoopTarget, TargetError, Vector3, non_negative, positive

FREQ_RANGE = (0.05, 0.25)


@dataclass(frozen=True)
class SineDistribution:
    """A ~ N(amp_mean, amp_std), f ~ N(freq_mean, freq_std), plane 50/50; clipped as documented."""

    amp_mean: float
    amp_std: float
    freq_mean: float = 0.1
    freq_std: float = 0.05

    def __post_init__(self) -> None:
        check_floats(self)
        non_negative(self.amp_std, "parameters.amp_std", "m/s")
        positive(self.freq_mean, "parameters.freq_mean", "Hz")
        non_negative(self.freq_std, "parameters.freq_std", "Hz")

    def sample(self, rng: np.random.Generator) -> SineManeuver:
        spread = 3 * self.amp_std
        amp = float(np.clip(rng.normal(self.amp_mean, self.amp_std), self.amp_mean - spread, self.amp_mean + spread))
        freq = float(np.clip(rng.normal(self.freq_mean, self.freq_std), *FREQ_RANGE))
        plane: Literal["xy", "yz"] = "xy" if rng.uniform() < 0.5 else "yz"
        return SineManeuver(amp, freq, plane)


@dataclass(frozen=True)
class SineManeuver(OpenLoopTarget):
    name: ClassVar[str] = "sine"
    Config: ClassVar[type[SineDistribution]] = SineDistribution

    amplitude: float
    frequency: float
    plane: Literal["xy", "yz"]
    forward_speed: float = 0.5

    def __post_init__(self) -> None:
        if not math.isfinite(self.amplitude):
            raise TargetError(f"maneuver amplitude={self.amplitude} is invalid: allowed a finite value (m/s)")
        if not (math.isfinite(self.frequency) and self.frequency > 0):
            raise TargetError(f"maneuver frequency={self.frequency} is invalid: allowed a finite value > 0 Hz")
        if self.plane not in ("xy", "yz"):
            raise TargetError(f"maneuver plane={self.plane!r} is invalid: allowed 'xy' or 'yz'")

    @classmethod
    def draw(cls, config: SineDistribution, rng: np.random.Generator) -> SineManeuver:
        return config.sample(rng)

    def velocity(self, t: float) -> Vector3:
        s = self.amplitude * math.sin(2.0 * math.pi * self.frequency * t)
        return (self.forward_speed, s, 0.0) if self.plane == "xy" else (self.forward_speed, 0.0, s)

    @property
    def max_speed(self) -> float:
        return math.hypot(self.forward_speed, self.amplitude)
