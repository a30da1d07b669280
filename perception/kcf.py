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
- ``max_window = 64``: a larger window (a close target, its box above 18 px) is resampled down to
  64 px before the FFTs, as OpenCV's own KCF caps its patch (at 80 x 80). Resampled, the box
  still spans 18 px (64 / 3.5), and a 100 px window costs a 64 px one's time plus the resampling
  (0.27 against 0.18 ms), not twice it (0.36 ms unresampled; ``benchmarks/kcf_speed.py``); on the
  development sequences the YOLO calls, RMSE and lost frames did not move measurably against 96
  (``docs/concepts/perception.md``).
- Window sizes come from ``cv2.getOptimalDFTSize``. Spectra are OpenCV's packed real DFT (CCS) in
  float32, multiplied by ``cv2.mulSpectrums`` as OpenCV's own KCF does (``cv2.dft`` took half the
  time of ``scipy.fft.rfft2``/``irfft2`` at 100 x 100 here); the regression's one division is in
  float64 (``_solve`` says why). Detect + update is 1.7-2.3x faster than the same steps on
  ``scipy.fft``, measured interleaved (``benchmarks/kcf_speed.py`` prints the costs).

Frames are RGB uint8 or grayscale (0-255). An RGB frame is cut to the search window before its
conversion to gray, which saves converting the whole 400 x 300 frame (50 us) every frame.

By default the box size is fixed between initialisations: in the tracking pipeline YOLO
re-detections refresh it. ``scale_step > 1`` searches three scales per detection (the window and
the box times 1/step, 1 and step; the off-unit peaks weighted by ``scale_weight``, as in the
multi-scale KCF of Li and Zhu 2014); measured on the development sequences in
``docs/concepts/perception.md``, it is off.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import cv2
import numpy as np

from perception.box import BoundingBox
from perception.confidence import apce
from perception.finite_floats import check_floats

_INVERSE = cv2.DFT_REAL_OUTPUT | cv2.DFT_SCALE  # cv2.idft of a packed spectrum, scaled like numpy's


@dataclass(frozen=True)
class KcfConfig:
    padding: float = 2.5
    lambda_: float = 1e-4
    output_sigma_factor: float = 1.0 / 16.0
    kernel_sigma: float = 0.2
    interp_factor: float = 0.075
    min_window: int = 48
    max_window: int = 64
    scale_step: float = 1.0
    scale_weight: float = 0.95

    def __post_init__(self) -> None:
        check_floats(self)
        if not (self.scale_step >= 1 and 0 < self.scale_weight <= 1):
            raise ValueError(f"kcf.scale_step={self.scale_step}, scale_weight={self.scale_weight}: allowed "
                             "scale_step >= 1 (1: no scale search) and 0 < scale_weight <= 1")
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


def _gaussian_labels(h: int, w: int, sigma: float) -> np.ndarray:
    """Gaussian regression target with its peak at (0, 0), wrapped around (circularly shifted).

    Separable: the outer product of two 1-D Gaussians, so ``exp`` runs on h + w values, not h w."""
    gy = np.exp(-0.5 * (((np.arange(h) + h // 2) % h - h // 2) / sigma) ** 2)  # index i holds offset i, wrapped
    gx = np.exp(-0.5 * (((np.arange(w) + w // 2) % w - w // 2) / sigma) ** 2)
    return np.outer(gy, gx).astype(np.float32)


@lru_cache(maxsize=32)
def _window_constants(h: int, w: int, lambda_: float) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Per template size, built once: the cosine window's gain and offset (``_features``), and the
    packed-spectrum mask of real slots with the regression's denominator offset (``_solve``):
    lambda on the real slots, 1 on the imaginary. Read-only."""
    cos = np.outer(np.hanning(h), np.hanning(w)).astype(np.float32)
    delta = np.zeros((h, w), dtype=np.float32)
    delta[0, 0] = 1.0
    real = cv2.dft(delta)  # a delta's spectrum: 1 on every real slot of the packed layout, 0 on the imaginary
    den_offset = real * np.float32(lambda_) + (np.float32(1.0) - real)
    out = (cos * np.float32(1 / 255.0), cos * np.float32(0.5), real, den_offset)
    for a in out:
        a.flags.writeable = False
    return out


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
            w, h = round(self._win[0] * self.config.scale_step), round(self._win[1] * self.config.scale_step)
        else:
            scale, tw, th = self._geometry(box)
            w, h = round(tw / scale), round(th / scale)
        return center[0] - w / 2, center[1] - h / 2, center[0] + w / 2, center[1] + h / 2

    def init(self, frame: np.ndarray, box: BoundingBox) -> None:
        """Train a fresh filter on ``box`` of an RGB or grayscale frame."""
        c = self.config
        self._scale, self._tw, self._th = self._geometry(box)
        self._win = (self._tw / self._scale, self._th / self._scale)  # window size in frame pixels
        self._cos_gain, self._cos_offset, self._real, self._den_offset = _window_constants(self._th, self._tw,
                                                                                            c.lambda_)
        sigma = np.sqrt(box.width * box.height) * self._scale * c.output_sigma_factor
        self._yf = cv2.dft(_gaussian_labels(self._th, self._tw, max(sigma, 0.5))) * self._real
        self.box = box
        x = self._features(frame, box.center)
        xf, xx = cv2.dft(x), float(np.vdot(x, x))
        self._alphaf = self._solve(xf, xx)
        self._x, self._xf, self._xx = x, xf, xx

    @property
    def template_size(self) -> tuple[int, int]:
        """(width, height) of the filter's template, in template pixels (the FFT size)."""
        return self._tw, self._th

    def _features(self, frame: np.ndarray, center: tuple[float, float], zoom: float = 1.0) -> np.ndarray:
        """The search window around ``center`` resampled to the template size, normalised and windowed.

        The window's pixels (and a 2 px margin) are cut out and turned gray before the sub-pixel
        resampling: 4x cheaper than ``cv2.getRectSubPix`` on the RGB frame, and the same pixels
        (a margin on the frame's border is replicated either way). ``zoom`` scales the window read."""
        w, h = round(self._win[0] * zoom), round(self._win[1] * zoom)
        fh, fw = frame.shape[:2]
        x0, y0 = max(math.floor(center[0] - w / 2) - 2, 0), max(math.floor(center[1] - h / 2) - 2, 0)
        x1, y1 = min(math.ceil(center[0] + w / 2) + 3, fw), min(math.ceil(center[1] + h / 2) + 3, fh)
        if x1 - x0 < 2 or y1 - y0 < 2:  # wholly outside the frame: the border pixels, replicated
            x0, y0, x1, y1 = 0, 0, fw, fh
        crop = frame[y0:y1, x0:x1]
        if crop.ndim == 3:
            crop = cv2.cvtColor(crop, cv2.COLOR_RGB2GRAY)
        patch = cv2.getRectSubPix(crop, (w, h), (center[0] - x0, center[1] - y0), patchType=cv2.CV_32F)
        if patch.shape != (self._th, self._tw):
            patch = cv2.resize(patch, (self._tw, self._th), interpolation=cv2.INTER_AREA)
        np.multiply(patch, self._cos_gain, out=patch)  # (pixel / 255 - 0.5) * cosine window, in place
        return np.subtract(patch, self._cos_offset, out=patch)

    def _kernel(self, xf: np.ndarray, yf: np.ndarray, xx: float, yy: float) -> np.ndarray:
        """Gaussian kernel correlation of two windows given their spectra (and squared norms)."""
        n = self._th * self._tw
        n_xy = cv2.idft(cv2.mulSpectrums(xf, yf, 0, conjB=True), flags=cv2.DFT_REAL_OUTPUT)  # n * <x, y shifted>
        s = 1.0 / (n * self.config.kernel_sigma**2)
        e = cv2.addWeighted(n_xy, 2.0 * s / n, n_xy, 0.0, -(xx + yy) * s)  # -|x - y shifted|^2 / (n sigma^2)
        cv2.min(e, 0.0, dst=e)
        return cv2.exp(e, dst=e)

    def _solve(self, xf: np.ndarray, xx: float) -> np.ndarray:
        """Dual coefficients (Fourier domain) of the ridge regression on a window, from its spectrum.

        The kernel of a window with itself is real and even (an autocorrelation), so its spectrum is
        real, as are the labels': the regression is one real division per frequency,
        ``yf / (kf + lambda)``; the imaginary slots hold float32 rounding of zeros. Not
        ``cv2.divSpectrums``: it adds its type's epsilon to |b|^2, and in float32 that 1.2e-7
        outweighs the smallest |k + lambda|^2 (lambda = 1e-4), a second regulariser that left the
        response peak 4 % below the paper's equations (tested). The imaginary slots need no zeroing:
        the labels' are exactly 0, and 0 over 1 plus a rounding error is exactly 0."""
        kf = cv2.dft(self._kernel(xf, xf, xx, xx))
        kf += self._den_offset
        return np.divide(self._yf, kf, out=kf)

    def detect(self, frame: np.ndarray, center: tuple[float, float] | np.ndarray | None = None) -> KcfResult:
        """Where the target moved: the response peak in the window around ``center`` (default:
        the last box's centre; a tracker with a motion model passes its prediction)."""
        if self.box is None:
            raise RuntimeError("Kcf.detect before init")
        cx, cy = self.box.center if center is None else (float(center[0]), float(center[1]))
        step = self.config.scale_step
        if step == 1:
            zoom, response = 1.0, self._response(frame, (cx, cy), 1.0)
        else:
            weight = self.config.scale_weight
            zoom, response = max(((z, self._response(frame, (cx, cy), z)) for z in (1.0, 1 / step, step)),
                                 key=lambda zr: float(zr[1].max()) * (1.0 if zr[0] == 1.0 else weight))
        extrema = cv2.minMaxLoc(response)
        px, py = extrema[3]
        sy, sx = _subpixel(response, py, px)
        if sy > self._th / 2:
            sy -= self._th
        if sx > self._tw / 2:
            sx -= self._tw
        nx, ny = cx + sx * zoom / self._scale, cy + sy * zoom / self._scale
        w, h = self.box.width * zoom, self.box.height * zoom
        box = BoundingBox(nx - w / 2, ny - h / 2, nx + w / 2, ny + h / 2)
        return KcfResult(box, response, extrema[1], apce(response, extrema[:2]))

    def _response(self, frame: np.ndarray, center: tuple[float, float], zoom: float) -> np.ndarray:
        """The filter's response over the window around ``center`` read at ``zoom``."""
        z = self._features(frame, center, zoom)
        kzf = cv2.dft(self._kernel(cv2.dft(z), self._xf, float(np.vdot(z, z)), self._xx))
        return cv2.idft(cv2.mulSpectrums(self._alphaf, kzf, 0), flags=_INVERSE)

    def update(self, frame: np.ndarray, box: BoundingBox) -> None:
        """Move to ``box``'s centre and blend the filter trained there into the model (``interp_factor``).

        The model's spectrum is blended too (the FFT is linear), which saves one FFT per frame.
        """
        eta = self.config.interp_factor
        assert self.box is not None, "Kcf.update() before init()"
        (cx, cy), w, h = box.center, self.box.width, self.box.height
        if self.config.scale_step != 1 and box.width > 0 and self.box.width > 0:
            zoom = box.width / self.box.width  # a scale the search chose: the box and the window follow
            w, h = w * zoom, h * zoom
            self._win, self._scale = (self._win[0] * zoom, self._win[1] * zoom), self._scale / zoom
        self.box = BoundingBox(cx - w / 2, cy - h / 2, cx + w / 2, cy + h / 2)
        x = self._features(frame, self.box.center)
        xf = cv2.dft(x)
        self._alphaf = cv2.addWeighted(self._alphaf, 1 - eta, self._solve(xf, float(np.vdot(x, x))), eta, 0.0)
        self._x = cv2.addWeighted(self._x, 1 - eta, x, eta, 0.0)
        self._xf = cv2.addWeighted(self._xf, 1 - eta, xf, eta, 0.0)
        self._xx = float(np.vdot(self._x, self._x))
