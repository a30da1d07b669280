"""Ground and sky painted behind the rendered bodies, per pixel, from the camera rays.

TinyRenderer spends about 9 ms of a 320 x 240 frame rasterising one textured ground quad
(measured: 13.3 ms with it, 4.7 ms without). A flat ground is exact to paint analytically
instead: each background pixel's ray meets the plane z = 0 at a known point, whose colour comes
from the tiled ground texture, hazed with distance; rays above the horizon get a sky gradient.
Bodies (scenery, drones) are rendered by PyBullet on top, so occlusion stays right. The ground
keeps its collision plane in PyBullet for physics and ray tests.
"""

from __future__ import annotations

import functools

import cv2
import numpy as np

from sim.scenery import SceneryConfig


@functools.cache
def _ground_levels(seed: int = 11, size: int = 256) -> tuple[np.ndarray, np.ndarray]:
    """Tileable dry-grass texture (float RGB), sharp and pre-blurred for distant ground."""
    rng = np.random.default_rng(seed)
    field = np.zeros((size, size))
    for scale, weight in ((8, 0.5), (32, 0.3), (128, 0.2)):
        noise = rng.uniform(-1.0, 1.0, (scale, scale))
        big = cv2.resize(np.tile(noise, (3, 3)), (3 * size, 3 * size), interpolation=cv2.INTER_CUBIC)
        field += weight * big[size:2 * size, size:2 * size]
    dry = np.array([176.0, 156.0, 104.0])
    green = np.array([122.0, 132.0, 74.0])
    mix = np.clip(0.5 + field, 0.0, 1.0)[..., None]
    sharp = dry * mix + green * (1.0 - mix) + rng.normal(0.0, 6.0, (size, size, 3))
    blurred = cv2.GaussianBlur(np.tile(sharp, (3, 3, 1)), (0, 0), 4.0)[size:2 * size, size:2 * size]
    return np.clip(sharp, 0, 255).astype(np.float32), blurred.astype(np.float32)


class Backdrop:
    """Paints ground (z = 0) and sky into the background pixels of a frame."""

    def __init__(self, config: SceneryConfig, ground_id: int) -> None:
        self.config = config
        self.ground_id = ground_id
        self._sharp, self._blurred = _ground_levels()
        self._n = self._sharp.shape[0]
        self._bits = self._n.bit_length() - 1
        if self._n != 1 << self._bits:
            raise ValueError(f"ground texture side {self._n} is not a power of 2")
        levels = np.concatenate([self._sharp.reshape(-1, 3), self._blurred.reshape(-1, 3)])  # sharp, then blurred
        self._levels = [np.ascontiguousarray(levels[:, c]) for c in range(3)]
        self._grid_key: tuple[int, ...] | None = None
        self._grid: tuple[np.ndarray, np.ndarray] = (np.zeros(0), np.zeros(0))
        self._horizon = np.asarray(config.sky_horizon, dtype=np.float32)
        self._zenith = np.asarray(config.sky_zenith, dtype=np.float32)

    def paint(self, rgb: np.ndarray, seg: np.ndarray, cam_pos: np.ndarray, r_wc: np.ndarray,
              xn: np.ndarray, yn: np.ndarray, origin: tuple[int, int] = (0, 0)) -> None:
        """Fill pixels with ``seg < 0`` in place; ground pixels get ``seg = ground_id``.

        ``xn``, ``yn`` are the whole frame's normalised ray coordinates; ``rgb`` and ``seg`` may be a
        region of that frame with its top-left pixel at ``origin``. Colours are computed at half
        resolution and upsampled (the backdrop is smooth: haze and a blurred far field), which is 4x
        less arithmetic; a region computes only the half-resolution pixels its upsampling reads, so
        its colours are the whole frame's to the bit. The ground/sky split of the segmentation is
        exact at full resolution.
        """
        if not rgb.flags.c_contiguous:
            raise ValueError("Backdrop.paint needs a C-contiguous rgb array (it is written in place by OpenCV)")
        bg = seg < 0
        if not bg.any():
            return
        h, w = seg.shape
        x0, y0 = origin
        xs, ys = self._half_grid(xn, yn)
        full_h, full_w = xn.shape
        if full_w % 2 or full_h % 2 or (w, h) == (full_w, full_h):
            small = self._colours(cam_pos, r_wc.astype(np.float32), xs, ys)
            up = cv2.resize(small, (full_w, full_h), interpolation=cv2.INTER_LINEAR)[y0:y0 + h, x0:x0 + w]
        else:  # an exact 2x upsampling is local: the half pixels around the region suffice
            hx0, hy0 = max(x0 // 2 - 1, 0), max(y0 // 2 - 1, 0)
            hx1, hy1 = min((x0 + w + 1) // 2 + 1, full_w // 2), min((y0 + h + 1) // 2 + 1, full_h // 2)
            small = self._colours(cam_pos, r_wc.astype(np.float32), xs[hy0:hy1, hx0:hx1], ys[hy0:hy1, hx0:hx1])
            up = cv2.resize(small, (2 * (hx1 - hx0), 2 * (hy1 - hy0)), interpolation=cv2.INTER_LINEAR)
            up = up[y0 - 2 * hy0:y0 - 2 * hy0 + h, x0 - 2 * hx0:x0 - 2 * hx0 + w]
        cv2.copyTo(up, bg.view(np.uint8), rgb)  # np.copyto(where=) broadcast over RGB is 10x slower
        if cam_pos[2] > 0:
            xr, yr = xn[y0:y0 + h, x0:x0 + w], yn[y0:y0 + h, x0:x0 + w]
            dz = r_wc[2, 0] * xr + r_wc[2, 1] * yr + r_wc[2, 2]
            seg[bg & (dz < 0)] = self.ground_id

    def _half_grid(self, xn: np.ndarray, yn: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        key = xn.shape
        if self._grid_key != key:
            h, w = key
            size = (max(w // 2, 1), max(h // 2, 1))
            self._grid = (cv2.resize(xn, size, interpolation=cv2.INTER_AREA),
                          cv2.resize(yn, size, interpolation=cv2.INTER_AREA))
            self._grid_key = key
        return self._grid

    def _colours(self, cam_pos: np.ndarray, r: np.ndarray, x: np.ndarray, y: np.ndarray) -> np.ndarray:
        """uint8 colours of the rays (x, y): sky above the horizon, hazed ground below.

        Channel by channel on (H, W) planes, merged at the end: numpy broadcasting over a trailing
        axis of 3 runs 20x slower than the same arithmetic on planes (measured, 150 x 200). The
        ground's arithmetic runs on the rays that hit it only (a region around the target straddles
        the horizon: about half its rays), element by element the same as over the whole plane. The
        two texture levels are one table per channel read by ``np.take``, and the tile index wraps
        with a bit mask (the texture side is a power of 2)."""
        dz = r[2, 0] * x + r[2, 1] * y + r[2, 2]
        norm = np.sqrt(x * x + y * y + 1.0)
        up = np.sqrt(np.clip(dz / norm, 0.0, 1.0))
        height = float(cam_pos[2])
        hit = dz < -1e-6
        channels = zip(self._horizon, self._zenith - self._horizon, strict=True)
        planes = [(h + dh * up).astype(np.uint8) for h, dh in channels]
        if height <= 0 or not hit.any():
            return cv2.merge(planes)
        xh, yh, dzh = x[hit], y[hit], dz[hit]
        t = -height / dzh
        gx = cam_pos[0] + t * (r[0, 0] * xh + r[0, 1] * yh + r[0, 2])
        gy = cam_pos[1] + t * (r[1, 0] * xh + r[1, 1] * yh + r[1, 2])
        scale, mask = self._n / self.config.ground_tile, self._n - 1
        dist = t * norm[hit]
        far = (dist > self.config.ground_blur_distance).astype(np.int64) << (2 * self._bits)
        flat = (((gy * scale).astype(np.int64) & mask) << self._bits) | ((gx * scale).astype(np.int64) & mask) | far
        haze = 1.0 - np.exp(-dist / self.config.haze_distance)
        for level, h, plane in zip(self._levels, self._horizon, planes, strict=True):
            col = np.take(level, flat)
            plane[hit] = (col + (h - col) * haze).astype(np.uint8)
        return cv2.merge(planes)
