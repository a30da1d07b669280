"""The paper's observation: a stack of the last tuples [xmin, ymin, xmax, ymax, d, vx, vy, vz, yaw].

The stack is flattened oldest-first into one vector of ``history * 9`` values (SB3's MLP
policies expect 1-D observations).

One source of truth for the environment and for learned controllers, which must build the
same vector from the same measurements. Box coordinates are zeros without a valid detection,
as in the paper; so is ``d`` when there is no range. With ``normalize`` (the default) box
coordinates are divided by the image size, ``d`` by ``range_scale``, velocities by the limits
and yaw by pi, so every feature is O(1) for a neural network; ``normalize=False`` gives the
paper's raw units (pixels, metres, m/s, radians).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from controllers.base import Limits, Measurement
from controllers.history_stack import HistoryStack
from controllers.typed_config import ConfigError, check_floats
from perception.camera_model import CameraIntrinsics

FEATURES = ("xmin", "ymin", "xmax", "ymax", "d", "vx", "vy", "vz", "yaw")


@dataclass(frozen=True)
class ObservationConfig:
    history: int = 5
    normalize: bool = True
    range_scale: float = 50.0

    def __post_init__(self) -> None:
        check_floats(self)
        if self.history < 1:
            raise ConfigError(f"observation.history={self.history} is invalid: allowed >= 1")
        if not self.range_scale > 0:
            raise ConfigError(f"observation.range_scale={self.range_scale} is invalid: allowed > 0")


class ObservationBuilder:
    """Keeps the last ``history`` feature rows; ``push`` returns the stacked observation."""

    def __init__(self, config: ObservationConfig, intrinsics: CameraIntrinsics, limits: Limits) -> None:
        self.config = config
        w, h = float(intrinsics.width), float(intrinsics.height)
        if config.normalize:
            self._scale = np.array([1 / w, 1 / h, 1 / w, 1 / h, 1 / config.range_scale,
                                    1 / limits.vx, 1 / limits.vy, 1 / limits.vz, 1 / math.pi])
            self.high = np.array([1, 1, 1, 1, 4, 3, 3, 3, 1], dtype=np.float32)
        else:
            self._scale = np.ones(len(FEATURES))
            lim = 3.0 * limits.as_array()[:3]
            self.high = np.array([w, h, w, h, 4 * config.range_scale, *lim, math.pi], dtype=np.float32)
        self.low = np.array([0, 0, 0, 0, 0, -self.high[5], -self.high[6], -self.high[7], -self.high[8]],
                            dtype=np.float32)
        self._history = HistoryStack(config.history, len(FEATURES), np.float32)

    @property
    def low_flat(self) -> np.ndarray:
        return np.tile(self.low, self.config.history)

    @property
    def high_flat(self) -> np.ndarray:
        return np.tile(self.high, self.config.history)

    def features(self, m: Measurement) -> np.ndarray:
        row = np.zeros(len(FEATURES))
        if m.box is not None:
            row[0:4] = m.box.as_tuple()
        if m.range is not None and m.box is not None:
            row[4] = m.range
        row[5:8] = m.velocity
        row[8] = math.remainder(m.yaw, 2.0 * math.pi)
        return np.clip(row * self._scale, self.low, self.high).astype(np.float32)

    def reset(self) -> None:
        self._history.reset()

    def push(self, m: Measurement) -> np.ndarray:
        return self._history.push(self.features(m))
