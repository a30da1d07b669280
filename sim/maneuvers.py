"""Target maneuvers: small objects with ``velocity(t)`` (world frame, m/s), and the paper's draws.

The paper's sine maneuvers fly ``v_x = 0.5`` forward and ``A sin(2 pi f t)`` laterally (XY plane)
or vertically (YZ plane). ``DISTRIBUTIONS`` holds the case-study draws of ``A`` and ``f``.

Clipping (documented physical range): ``f`` is clipped to [0.05, 0.25] Hz and ``A`` to
[mu_A - 3 sigma_A, mu_A + 3 sigma_A]. A negative amplitude is a mirrored maneuver (XY: to the
other side first; YZ: down first), kept as drawn, so low_amp's A ~ N(1, 1) is not turned into
straight lines. A YZ target's altitude swings by ``2 A / (2 pi f)`` on one side of its start;
the 0.05 Hz floor bounds the strongest high_amp climb (13 m/s) to 83 m and the deepest dive
(low_amp, A = -2 m/s) to 13 m, under the 50 m start altitude. 0.25 Hz is the nominal mean
plus 3 sigma.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal, Protocol

import numpy as np

from controllers.typed_config import ConfigError


class Maneuver(Protocol):
    def velocity(self, t: float) -> tuple[float, float, float]:
        """Commanded target velocity at time t (world frame, m/s)."""
        ...


@dataclass(frozen=True)
class SineManeuver:
    amplitude: float
    frequency: float
    plane: Literal["xy", "yz"]
    forward_speed: float = 0.5

    def __post_init__(self) -> None:
        if not math.isfinite(self.amplitude):
            raise ConfigError(f"maneuver amplitude={self.amplitude} is invalid: allowed a finite value (m/s)")
        if not (math.isfinite(self.frequency) and self.frequency > 0):
            raise ConfigError(f"maneuver frequency={self.frequency} is invalid: allowed a finite value > 0 Hz")
        if self.plane not in ("xy", "yz"):
            raise ConfigError(f"maneuver plane={self.plane!r} is invalid: allowed 'xy' or 'yz'")

    def velocity(self, t: float) -> tuple[float, float, float]:
        s = self.amplitude * math.sin(2.0 * math.pi * self.frequency * t)
        return (self.forward_speed, s, 0.0) if self.plane == "xy" else (self.forward_speed, 0.0, s)


@dataclass(frozen=True)
class LineManeuver:
    direction: tuple[float, float, float]
    speed: float

    def velocity(self, t: float) -> tuple[float, float, float]:
        d = np.asarray(self.direction, dtype=np.float64)
        d = d / max(float(np.linalg.norm(d)), 1e-12) * self.speed
        return (float(d[0]), float(d[1]), float(d[2]))


@dataclass(frozen=True)
class CircleManeuver:
    """Horizontal circle of the given speed and radius (counter-clockwise for radius > 0)."""

    speed: float
    radius: float
    climb: float = 0.0

    def velocity(self, t: float) -> tuple[float, float, float]:
        w = self.speed / self.radius
        return (self.speed * math.cos(w * t), self.speed * math.sin(w * t), self.climb)


@dataclass(frozen=True)
class RandomManeuver:
    """Smooth random velocity: knots every ``knot_dt`` seconds, cosine-interpolated."""

    knots: tuple[tuple[float, float, float], ...]
    knot_dt: float

    @classmethod
    def draw(cls, rng: np.random.Generator, duration: float, speed: float = 2.0,
             knot_dt: float = 3.0, vertical_scale: float = 0.3) -> RandomManeuver:
        n = math.ceil(duration / knot_dt) + 2
        vel = rng.normal(0.0, speed, size=(n, 3)) * np.array([1.0, 1.0, vertical_scale])
        return cls(tuple((float(row[0]), float(row[1]), float(row[2])) for row in vel), knot_dt)

    def velocity(self, t: float) -> tuple[float, float, float]:
        k = min(int(t // self.knot_dt), len(self.knots) - 2)
        s = min(max(t / self.knot_dt - k, 0.0), 1.0)
        w = 0.5 - 0.5 * math.cos(math.pi * s)
        a, b = self.knots[k], self.knots[k + 1]
        return (a[0] + w * (b[0] - a[0]), a[1] + w * (b[1] - a[1]), a[2] + w * (b[2] - a[2]))


FREQ_RANGE = (0.05, 0.25)


@dataclass(frozen=True)
class SineDistribution:
    """A ~ N(amp_mean, amp_std), f ~ N(freq_mean, freq_std), plane 50/50; clipped as documented."""

    amp_mean: float
    amp_std: float
    freq_mean: float = 0.1
    freq_std: float = 0.05

    def sample(self, rng: np.random.Generator) -> SineManeuver:
        spread = 3 * self.amp_std
        amp = float(np.clip(rng.normal(self.amp_mean, self.amp_std), self.amp_mean - spread, self.amp_mean + spread))
        freq = float(np.clip(rng.normal(self.freq_mean, self.freq_std), *FREQ_RANGE))
        plane: Literal["xy", "yz"] = "xy" if rng.uniform() < 0.5 else "yz"
        return SineManeuver(amp, freq, plane)


DISTRIBUTIONS: dict[str, SineDistribution] = {
    "nominal": SineDistribution(5.0, 1.0),
    "low_amp": SineDistribution(1.0, 1.0),
    "high_amp": SineDistribution(10.0, 1.0),
    # the design point the baseline's gains are tuned at (A = 5, f = 0.1 exactly; plane 50/50)
    "design": SineDistribution(5.0, 0.0, 0.1, 0.0),
}


class UnknownDistributionError(ConfigError):
    """A maneuver distribution name that is not in ``DISTRIBUTIONS``."""


def distribution(name: str) -> SineDistribution:
    try:
        return DISTRIBUTIONS[name]
    except KeyError:
        raise UnknownDistributionError(
            f"unknown distribution {name!r}: allowed {', '.join(DISTRIBUTIONS)}"
        ) from None
