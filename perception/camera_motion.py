"""How the camera moved between two frames, and where that moves a pixel.

A drone knows its own rotation between frames (the gyro, or here the chaser's attitude); a phone or
a gimbal knows the operator's. For a distant target the image motion a rotation ``R`` causes is the
homography ``K R K^-1``: subtracting it leaves the target's own motion, which is what the tracker's
physics check is about. A translation matters only for a near point and needs its depth.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from perception.camera_model import CameraIntrinsics


@dataclass(frozen=True)
class CameraMotion:
    """``rotation`` maps a direction in the previous frame's optical axes (x right, y down, z forward)
    to the current frame's; ``translation`` is the camera centre's displacement, in metres, in the
    current frame's optical axes (None: unknown)."""

    rotation: np.ndarray
    intrinsics: CameraIntrinsics
    translation: np.ndarray | None = None

    def __post_init__(self) -> None:
        r = np.asarray(self.rotation, dtype=np.float64)
        if r.shape != (3, 3) or not _is_rotation(r):
            raise ValueError(f"camera motion rotation must be a 3 x 3 rotation matrix, got {r.tolist()}")
        object.__setattr__(self, "rotation", r)
        if self.translation is not None:
            t = np.asarray(self.translation, dtype=np.float64)
            if t.shape != (3,) or not np.all(np.isfinite(t)):
                raise ValueError(f"camera motion translation must be 3 finite metres, got {t.tolist()}")
            object.__setattr__(self, "translation", t)

    @classmethod
    def between(cls, r_prev: np.ndarray, r_curr: np.ndarray, intrinsics: CameraIntrinsics,
                c_prev: np.ndarray | None = None, c_curr: np.ndarray | None = None) -> CameraMotion:
        """From two camera poses: world<-optical rotations and, optionally, camera centres (world)."""
        translation = None
        if c_prev is not None and c_curr is not None:
            translation = r_curr.T @ (np.asarray(c_curr) - np.asarray(c_prev))
        return cls(r_curr.T @ r_prev, intrinsics, translation)

    def warp(self, u: np.ndarray, depth: float | None = None) -> np.ndarray:
        """Where pixel ``u`` (2,) of the previous frame is in this one: a point at infinity, or at
        ``depth`` metres along the previous optical axis when that and the translation are known."""
        k = self.intrinsics
        ray = np.array([(u[0] - k.cx) / k.fx, (u[1] - k.cy) / k.fy, 1.0])
        if depth is not None and self.translation is not None:
            p = self.rotation @ (ray * depth) - self.translation
        else:
            p = self.rotation @ ray
        if p[2] <= 0:
            return np.array(u, dtype=np.float64)  # turned away: leave the point where it was
        return np.array([k.fx * p[0] / p[2] + k.cx, k.fy * p[1] / p[2] + k.cy])


_EYE = np.eye(3)


def _is_rotation(r: np.ndarray) -> bool:
    """Orthonormal within 1e-6 and right-handed: the tracker builds one motion a frame, and
    ``np.allclose`` plus ``np.linalg.det`` cost 0.1 ms of it (measured)."""
    if not (np.abs(r @ r.T - _EYE) <= 1e-6).all():
        return False
    (a, b, c), (d, e, f), (g, h, i) = r.tolist()
    return a * (e * i - f * h) - b * (d * i - f * g) + c * (d * h - e * g) > 0
