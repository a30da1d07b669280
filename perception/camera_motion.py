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
        """Where pixel ``u`` of the previous frame is in this one, for one pixel (2,) or several
        (N, 2) at once: a point at infinity, or at ``depth`` metres along the previous optical axis
        when that and the translation are known. A point the rotation turns behind the camera stays
        where it was."""
        k = self.intrinsics
        pts = np.asarray(u, dtype=np.float64).reshape(-1, 2)
        if depth is None or self.translation is None:
            h0, h1, h2, h3, h4, h5, h6, h7, h8 = self._homography
            rows = []
            for x, y in pts.tolist():  # a few points: Python floats beat numpy's per-call cost
                p2 = h6 * x + h7 * y + h8
                rows.append(((h0 * x + h1 * y + h2) / p2, (h3 * x + h4 * y + h5) / p2) if p2 > 0 else (x, y))
            return np.array(rows).reshape(np.shape(u))
        rays = np.column_stack(((pts[:, 0] - k.cx) / k.fx, (pts[:, 1] - k.cy) / k.fy, np.ones(len(pts))))
        p = (rays * depth) @ self.rotation.T - self.translation
        ahead = p[:, 2] > 0
        z = np.where(ahead, p[:, 2], 1.0)
        out = np.where(ahead[:, None], np.column_stack((k.fx * p[:, 0] / z + k.cx, k.fy * p[:, 1] / z + k.cy)), pts)
        return out.reshape(np.shape(u))

    @property
    def _homography(self) -> tuple[float, ...]:
        """``K R K^-1`` row by row, built on first use (in Python floats: a 3 x 3 numpy product
        costs more than the nine sums)."""
        h = self.__dict__.get("_h")
        if h is None:
            k = self.intrinsics
            (a, b, c), (d, e, f), (g, i, j) = self.rotation.tolist()
            rk = ((a / k.fx, b / k.fy, c - a * k.cx / k.fx - b * k.cy / k.fy),  # R K^-1
                  (d / k.fx, e / k.fy, f - d * k.cx / k.fx - e * k.cy / k.fy),
                  (g / k.fx, i / k.fy, j - g * k.cx / k.fx - i * k.cy / k.fy))
            h = (*(k.fx * x + k.cx * z for x, z in zip(rk[0], rk[2], strict=True)),
                 *(k.fy * y + k.cy * z for y, z in zip(rk[1], rk[2], strict=True)), *rk[2])
            object.__setattr__(self, "_h", h)
        return h


_EYE = np.eye(3)


def _is_rotation(r: np.ndarray) -> bool:
    """Orthonormal within 1e-6 and right-handed: the tracker builds one motion a frame, and
    ``np.allclose`` plus ``np.linalg.det`` cost 0.1 ms of it (measured)."""
    if not (np.abs(r @ r.T - _EYE) <= 1e-6).all():
        return False
    (a, b, c), (d, e, f), (g, h, i) = r.tolist()
    return a * (e * i - f * h) - b * (d * i - f * g) + c * (d * h - e * g) > 0
