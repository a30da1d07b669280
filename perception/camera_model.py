"""Pinhole camera intrinsics: the single world<->pixel model shared by rendering and sensing."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True, slots=True)
class CameraIntrinsics:
    """Pinhole intrinsics in pixels; optical frame x right, y down, z forward.

    Pixel (i, j) covers [i, i+1) x [j, j+1), so the image centre of a W x H frame is (W/2, H/2).
    """

    width: int
    height: int
    fx: float
    fy: float
    cx: float
    cy: float

    @classmethod
    def from_fov(cls, width: int, height: int, hfov_deg: float) -> CameraIntrinsics:
        """Square pixels, principal point at the centre, focal length from the horizontal FOV."""
        if not (isinstance(width, int) and isinstance(height, int)) or width <= 0 or height <= 0:
            raise ValueError(f"image size {width}x{height} is invalid: need positive integers")
        if not 0.0 < hfov_deg < 180.0:
            raise ValueError(f"hfov_deg={hfov_deg} is invalid: allowed 0 < hfov_deg < 180")
        fx = 0.5 * width / math.tan(math.radians(hfov_deg) / 2.0)
        return cls(width, height, fx, fx, 0.5 * width, 0.5 * height)

    @property
    def hfov(self) -> float:
        return 2.0 * math.atan(0.5 * self.width / self.fx)

    @property
    def vfov(self) -> float:
        return 2.0 * math.atan(0.5 * self.height / self.fy)

    @property
    def diagonal(self) -> float:
        return math.hypot(self.width, self.height)

    def project(self, points_cam: np.ndarray) -> np.ndarray:
        """Optical-frame points (N, 3) with z > 0 to pixels (N, 2)."""
        z = points_cam[:, 2]
        return np.stack(
            (self.fx * points_cam[:, 0] / z + self.cx, self.fy * points_cam[:, 1] / z + self.cy), axis=1
        )

    def bearing(self, u: float, v: float) -> np.ndarray:
        """Unit ray in the optical frame through pixel coordinates (u, v)."""
        ray = np.array([(u - self.cx) / self.fx, (v - self.cy) / self.fy, 1.0])
        return ray / np.linalg.norm(ray)
