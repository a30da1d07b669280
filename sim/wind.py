"""Seeded wind gusts: a mean wind plus an Ornstein-Uhlenbeck gust per axis.

The OU process is the first-order (Dryden-like) gust model: exponential correlation with time
constant ``tau`` and stationary standard deviation ``sigma``. It is sampled exactly at the
control period and held over the physics substeps; the field is uniform in space (the two
drones are metres apart, far less than a gust's correlation length).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from controllers.typed_config import ConfigError, check_floats


@dataclass(frozen=True)
class WindConfig:
    """Light gusts by default (0.5 m/s horizontal, 0.2 m/s vertical, 3 s correlation)."""

    enabled: bool = True
    mean: tuple[float, float, float] = (0.0, 0.0, 0.0)
    sigma_xy: float = 0.5
    sigma_z: float = 0.2
    tau: float = 3.0

    def __post_init__(self) -> None:
        check_floats(self)
        if self.sigma_xy < 0 or self.sigma_z < 0:
            raise ConfigError(f"wind sigma ({self.sigma_xy}, {self.sigma_z}) is invalid: allowed >= 0")
        if not self.tau > 0:
            raise ConfigError(f"wind.tau={self.tau} is invalid: allowed > 0")


class Wind:
    """Wind velocity (world frame, m/s) advanced once per control step."""

    def __init__(self, config: WindConfig, rng: np.random.Generator) -> None:
        self.config = config
        self._rng = rng
        self._sigma = np.array([config.sigma_xy, config.sigma_xy, config.sigma_z])
        self._gust = self._sigma * rng.standard_normal(3) if config.enabled else np.zeros(3)

    @property
    def velocity(self) -> tuple[float, float, float]:
        if not self.config.enabled:
            return (0.0, 0.0, 0.0)
        v = np.asarray(self.config.mean) + self._gust
        return (float(v[0]), float(v[1]), float(v[2]))

    def advance(self, dt: float) -> None:
        if not self.config.enabled:
            return
        decay = math.exp(-dt / self.config.tau)
        noise = self._sigma * math.sqrt(1.0 - decay * decay) * self._rng.standard_normal(3)
        self._gust = decay * self._gust + noise
