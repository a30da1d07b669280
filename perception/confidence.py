"""Confidence of a tracker's result: APCE (LMCF, Wang et al. 2017) and PSR (MOSSE) of a
correlation-filter response map, and the appearance match of its box against the detector's.

APCE = |R_max - R_min|^2 / mean_{w,h}((R(w,h) - R_min)^2). The denominator is the *mean* over the
W x H map, as in the LMCF paper; the authors' released tracking code divides by the sum, which
makes APCE W*H times smaller and its thresholds meaningless at another window size.
A sharp single peak gives a large APCE; a flat or multi-modal map (target lost or occluded) a
small one.
"""

from __future__ import annotations

import cv2
import numpy as np

from perception.box import BoundingBox


def apce(response: np.ndarray, extrema: tuple[float, float] | None = None) -> float:
    """From OpenCV's extrema and moments: mean((R - R_min)^2) = var(R) + (mean(R) - R_min)^2.
    ``extrema``: the map's (min, max) where the caller has them (KCF finds its peak with them)."""
    r = np.asarray(response, dtype=np.float32)
    r_min, r_max = cv2.minMaxLoc(r)[:2] if extrema is None else extrema
    mean, std = (float(v[0, 0]) for v in cv2.meanStdDev(r))
    denom = std * std + (mean - r_min) ** 2
    return (r_max - r_min) ** 2 / denom if denom > 0 else 0.0


def psr(response: np.ndarray, exclude: int = 11) -> float:
    """Peak-to-sidelobe ratio: (peak - mean) / std of the map outside an ``exclude`` square at the peak.

    The map is treated as circular (a correlation filter's response wraps around). Sidelobe
    moments come from whole-map sums minus the excluded square's, with no mask allocation.
    """
    h, w = response.shape
    flat = int(np.argmax(response))
    py, px = divmod(flat, w)
    half = exclude // 2
    rows = np.arange(py - half, py + half + 1) % h
    cols = np.arange(px - half, px + half + 1) % w
    core = response[np.ix_(rows, cols)]
    r64 = response.astype(np.float64, copy=False)
    n = r64.size - core.size
    s1 = float(r64.sum()) - float(core.sum(dtype=np.float64))
    s2 = float(np.vdot(r64, r64)) - float(np.vdot(core.astype(np.float64), core.astype(np.float64)))
    if n <= 1:
        return 0.0
    mean = s1 / n
    var = max(s2 / n - mean * mean, 0.0)
    return (float(response.flat[flat]) - mean) / np.sqrt(var) if var > 0 else 0.0


def _patch_size(box: BoundingBox, pad: int) -> tuple[int, int]:
    return max(4, round(box.width) + 2 * pad), max(4, round(box.height) + 2 * pad)


def patch_rect(box: BoundingBox, pad: int = 2) -> tuple[float, float, float, float]:
    """The frame pixels ``box_patch`` reads (before its bilinear margin)."""
    (w, h), (cx, cy) = _patch_size(box, pad), box.center
    return cx - w / 2, cy - h / 2, cx + w / 2, cy + h / 2


def box_patch(frame: np.ndarray, box: BoundingBox, pad: int = 2) -> np.ndarray:
    """The grayscale float32 pixels of ``box`` grown by ``pad`` px a side (sub-pixel centred)."""
    patch = cv2.getRectSubPix(frame, _patch_size(box, pad), box.center)
    if patch.ndim == 3:
        patch = cv2.cvtColor(patch, cv2.COLOR_RGB2GRAY)
    return patch.astype(np.float32)


def ncc(a: np.ndarray, b: np.ndarray) -> float:
    """Zero-mean normalised cross-correlation of two same-size patches, in [-1, 1].

    0 when the shapes differ or either patch is flat (no structure to compare).
    """
    if a.shape != b.shape:
        return 0.0
    da = a - a.mean()
    db = b - b.mean()
    denom = float(np.sqrt(np.vdot(da, da) * np.vdot(db, db)))
    return float(np.vdot(da, db)) / denom if denom > 1e-6 else 0.0


class Template:
    """A reference patch that many patches are compared with by ``ncc``: its zero-mean pixels and
    norm are computed once, and since those sum to zero, NCC needs only three sums of the other
    patch, sum(a), sum(a^2) and sum(a t0) (float64; 4x cheaper than ``ncc`` on a 21 x 13 patch)."""

    def __init__(self, patch: np.ndarray) -> None:
        t = patch.astype(np.float64)
        self.shape = patch.shape
        self._zero_mean = t - t.mean()
        self._norm2 = float(np.vdot(self._zero_mean, self._zero_mean))

    def ncc(self, patch: np.ndarray) -> float:
        """``ncc(patch, template)``, to float64 rounding."""
        if patch.shape != self.shape:
            return 0.0
        a = patch.astype(np.float64)
        s = float(a.sum())
        var_n = max(float(np.vdot(a, a)) - s * s / a.size, 0.0)
        denom = float(np.sqrt(var_n * self._norm2))
        return float(np.vdot(a, self._zero_mean)) / denom if denom > 1e-6 else 0.0
