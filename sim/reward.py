"""The paper's reward R = R_a + R_t + R_c (Pothuri et al. 2025), zero on steps without a detection.

- alignment ``R_a = exp(-alpha_1 * u_T / norm)``, ``u_T`` the box centre's pixel distance from
  the image centre and ``norm`` the image half-diagonal (the authors' released code) or the
  full diagonal (the paper's formula);
- distance ``R_t = exp(-alpha_2 * |d - d*|)`` with the true distance (privileged in simulation);
- continuity ``R_c = 1 / exp(1 - 2x) = exp(2x - 1)``, ``x = n / n_max``, n the consecutive
  detection steps and n_max the episode's step limit.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

from controllers.typed_config import ConfigError, check_floats
from perception.box import BoundingBox
from perception.camera_model import CameraIntrinsics


@dataclass(frozen=True)
class RewardConfig:
    alpha_1: float = 1.0
    alpha_2: float = 0.5
    alignment_norm: Literal["half_diagonal", "diagonal"] = "half_diagonal"

    def __post_init__(self) -> None:
        check_floats(self)
        if self.alpha_1 < 0 or self.alpha_2 < 0:
            raise ConfigError(f"reward alphas ({self.alpha_1}, {self.alpha_2}) are invalid: allowed >= 0")


@dataclass(frozen=True)
class RewardTerms:
    alignment: float = 0.0
    distance: float = 0.0
    continuity: float = 0.0

    @property
    def total(self) -> float:
        return self.alignment + self.distance + self.continuity


def reward_terms(config: RewardConfig, box: BoundingBox | None, intrinsics: CameraIntrinsics,
                 distance: float, desired_distance: float, consecutive: int, max_steps: int) -> RewardTerms:
    if box is None:
        return RewardTerms()
    u, v = box.center
    u_t = math.hypot(u - intrinsics.cx, v - intrinsics.cy)
    norm = intrinsics.diagonal * (0.5 if config.alignment_norm == "half_diagonal" else 1.0)
    r_a = math.exp(-config.alpha_1 * u_t / norm)
    r_t = math.exp(-config.alpha_2 * abs(distance - desired_distance))
    r_c = math.exp(2.0 * consecutive / max_steps - 1.0)
    return RewardTerms(r_a, r_t, r_c)
