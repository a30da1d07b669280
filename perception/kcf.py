"""Kernelized Correlation Filter (Henriques et al., TPAMI 2015) on grayscale pixels.

A ridge regression over all cyclic shifts of the search window, solved in the Fourier domain with
a Gaussian kernel. Detection (``detect``) and model update (``update``) are separate steps so a
caller can check a detection before letting the filter learn from it; every detection exposes
its response map.

Defaults and why:
- ``padding = 2.5``: the window is 3.5x the target. The TPAMI 1.5 left too little room for a
  17 px target under a shaking camera: on the development sequences (``data/detector/dev``, seed
  800000, not the evaluation set) the share of KCF frames within 3 px of the truth rose from 61 %
  to 87 % with 2.5 and ``min_window`` 48 px.
- ``output_sigma_factor = 1/16``: measured here, it tracked every synthetic sequence at sub-pixel
  error where the TPAMI 0.1 lost two of four (measured on this project's synthetic sequences).
- ``kernel_sigma = 0.2``, ``lambda_ = 1e-4``: the TPAMI values for raw pixels.
- ``interp_factor = 0.075``: the TPAMI value; the model adapts over about 13 frames.
- ``max_window = 96``: a larger window (a close target) is resampled down to 96 px before the FFTs,
  which bounds the cost (0.4 ms at 100 x 100, measured) without losing the peak.
- Window sizes come from ``cv2.getOptimalDFTSize``; FFTs are ``scipy.fft.rfft2`` in float32.

Frames are RGB uint8 or grayscale float32 (0-255). An RGB frame is cut to the search window before
its conversion to gray, which saves converting the whole 400 x 300 frame (50 us) every frame.

The box size is fixed between initialisations (no scale search): in the tracking pipeline YOLO
re-detections refresh it.
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np
import scipy.fft as sfft

from perception.box import BoundingBox
from perception.confidence import apce, psr


@dataclass(frozen=True)
class KcfConfig:
    padding: float = 2.5
    lambda_: float = 1e-4
    output_sigma_factor: float = 1.0 / 16.0
    kernel_sigma: float = 0.2
    interp_factor: float = 0.075
    min_window: int = 48
    max_window: int = 96

    def __post_init__(self) -> None:
        if not self.padding >= 0:
            raise ValueError(f"kcf.padding={self.padding} is invalid: allowed >= 0")
        if not 0 < self.interp_factor <= 1:
            raise ValueError(f"kcf.interp_factor={self.interp_factor} is invalid: allowed (0, 1]")
        if self.min_window < 8 or self.max_window < self.min_window:
            raise ValueError(f"kcf windows min={self.min_window}, max={self.max_window}: need 8 <= min <= max")


@dataclass(frozen=True)
class KcfResult:
    box: BoundingBox
    response: np.ndarray  # (h, w) response map over the search window (template pixels)
    peak: float
    apce: float
    psr: float


def _gaussian_labels(h: int, w: int, sigma: float) -> np.ndarray:
    """Gaussian regression target with its peak at (0, 0), wrapped around (circularly shifted)."""
    ys = np.arange(h) - h // 2
    xs = np.arange(w) - w // 2
    g = np.exp(-0.5 * (ys[:, None] ** 2 + xs[None, :] ** 2) / sigma**2)
    return np.roll(g, (-(h // 2), -(w // 2)), axis=(0, 1)).astype(np.float32)


def _subpixel(r: np.ndarray, y: int, x: int) -> tuple[float, float]:
    """Parabolic refinement of the peak along each axis (circular neighbours)."""
    h, w = r.shape

    def vertex(left: float, centre: float, right: float) -> float:
        denom = left - 2 * centre + right
        return 0.5 * (left - right) / denom if denom < 0 else 0.0

    dy = vertex(r[(y - 1) % h, x], r[y, x], r[(y + 1) % h, x])
    dx = vertex(r[y, (x - 1) % w], r[y, x], r[y, (x + 1) % w])
    return y + dy, x + dx


class Kcf:
    """One target's filter. ``init`` on a box, then ``detect`` / ``update`` per frame."""

    def __init__(self, config: KcfConfig | None = None) -> None:
        self.config = config or KcfConfig()
        self.box: BoundingBox | None = None

    def _geometry(self, box: BoundingBox) -> tuple[float, int, int]:
        """(scale, template width, template height) of a filter trained on ``box``."""
        c = self.config
        win_w = max(c.min_window, int(np.ceil(box.width * (1 + c.padding))))
        win_h = max(c.min_window, int(np.ceil(box.height * (1 + c.padding))))
        scale = min(1.0, c.max_window / max(win_w, win_h))
        return (scale, cv2.getOptimalDFTSize(max(8, round(win_w * scale))),
                cv2.getOptimalDFTSize(max(8, round(win_h * scale))))

    def read_rect(self, center: tuple[float, float], box: BoundingBox | None = None
                  ) -> tuple[float, float, float, float]:
        """The frame pixels a window around ``center`` reads: the current filter's, or the one
        ``init`` on ``box`` would train (what a caller renders before ``init``/``detect``/``update``)."""
        if box is None:
            w, h = round(self._win[0]), round(self._win[1])
        else:
            scale, tw, th = self._geometry(box)
            w, h = round(tw / scale), round(th / scale)
        return center[0] - w / 2, center[1] - h / 2, center[0] + w / 2, center[1] + h / 2

    def init(self, frame: np.ndarray, box: BoundingBox) -> None:
        """Train a fresh filter on ``box`` of an RGB or grayscale frame."""
        c = self.config
        self._scale, self._tw, self._th = self._geometry(box)
        self._win = (self._tw / self._scale, self._th / self._scale)  # window size in frame pixels
        self._cos = np.outer(np.hanning(self._th), np.hanning(self._tw)).astype(np.float32)
        sigma = np.sqrt(box.width * box.height) * self._scale * c.output_sigma_factor
        self._yf = sfft.rfft2(_gaussian_labels(self._th, self._tw, max(sigma, 0.5)))
        self.box = box
        x = self._features(frame, box.center)
        xf, xx = sfft.rfft2(x), float(np.vdot(x, x))
        self._alphaf = self._solve(xf, xx)
        self._x, self._xf, self._xx = x, xf, xx

    @property
    def template_size(self) -> tuple[int, int]:
        """(width, height) of the filter's template, in template pixels (the FFT size)."""
        return self._tw, self._th

    def _features(self, frame: np.ndarray, center: tuple[float, float]) -> np.ndarray:
        """The search window around ``center`` resampled to the template size, normalised and windowed."""
        patch = cv2.getRectSubPix(frame, (round(self._win[0]), round(self._win[1])), center)
        if patch.ndim == 3:
            patch = cv2.cvtColor(patch, cv2.COLOR_RGB2GRAY)
        if patch.shape != (self._th, self._tw):
            patch = cv2.resize(patch, (self._tw, self._th), interpolation=cv2.INTER_AREA)
        return (patch.astype(np.float32) * np.float32(1 / 255.0) - np.float32(0.5)) * self._cos

    def _kernel(self, xf: np.ndarray, yf: np.ndarray, xx: float, yy: float) -> np.ndarray:
        """Gaussian kernel correlation of two windows given their spectra (and squared norms)."""
        n = self._th * self._tw
        xy = sfft.irfft2(xf * np.conj(yf), s=(self._th, self._tw))
        d = np.maximum(0.0, (xx + yy - 2.0 * xy) / n)
        return np.exp(-d / self.config.kernel_sigma**2).astype(np.float32)

    def _solve(self, xf: np.ndarray, xx: float) -> np.ndarray:
        """Dual coefficients (Fourier domain) of the ridge regression on a window, from its spectrum."""
        return self._yf / (sfft.rfft2(self._kernel(xf, xf, xx, xx)) + self.config.lambda_)

    def detect(self, frame: np.ndarray, center: tuple[float, float] | np.ndarray | None = None) -> KcfResult:
        """Where the target moved: the response peak in the window around ``center`` (default:
        the last box's centre; a tracker with a motion model passes its prediction)."""
        if self.box is None:
            raise RuntimeError("Kcf.detect before init")
        cx, cy = self.box.center if center is None else (float(center[0]), float(center[1]))
        z = self._features(frame, (cx, cy))
        zf = sfft.rfft2(z)
        kzf = sfft.rfft2(self._kernel(zf, self._xf, float(np.vdot(z, z)), self._xx))
        response = sfft.irfft2(self._alphaf * kzf, s=(self._th, self._tw)).astype(np.float32)
        py, px = np.unravel_index(int(np.argmax(response)), response.shape)
        sy, sx = _subpixel(response, int(py), int(px))
        if sy > self._th / 2:
            sy -= self._th
        if sx > self._tw / 2:
            sx -= self._tw
        nx, ny = cx + sx / self._scale, cy + sy / self._scale
        w, h = self.box.width, self.box.height
        box = BoundingBox(nx - w / 2, ny - h / 2, nx + w / 2, ny + h / 2)
        return KcfResult(box, response, float(response[py, px]), apce(response), psr(response))

    def update(self, frame: np.ndarray, box: BoundingBox) -> None:
        """Move to ``box``'s centre and blend the filter trained there into the model (``interp_factor``).

        The model's spectrum is blended too (the FFT is linear), which saves one FFT per frame.
        """
        eta = self.config.interp_factor
        assert self.box is not None, "Kcf.update() before init()"
        (cx, cy), w, h = box.center, self.box.width, self.box.height
        self.box = BoundingBox(cx - w / 2, cy - h / 2, cx + w / 2, cy + h / 2)
        x = self._features(frame, self.box.center)
        xf = sfft.rfft2(x)
        self._alphaf = (1 - eta) * self._alphaf + eta * self._solve(xf, float(np.vdot(x, x)))
        self._x = (1 - eta) * self._x + eta * x
        self._xf = (1 - eta) * self._xf + eta * xf
        self._xx = float(np.vdot(self._x, self._x))
