"""Projected perception: the target's true box through the camera model, and a detector error model.

``TargetProjector`` gives the ground truth of one frame without rendering: the box of the
target's outline points projected through the FPV camera, the fraction of it inside the image,
and occlusion by ray tests against the scenery. ``ProjectedPerception`` turns that truth into
what a detector would report: misses that grow as the target gets small, leaves the image or
hides behind scenery; box jitter; rare false positives. Its parameters are the defaults of
``DetectorErrorModel``, fitted against the real detector by ``chasebench calibrate-sensing``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from controllers.typed_config import ConfigError, check_floats
from perception.box import BoundingBox, Detection
from perception.detector import DETECTION_THRESHOLD
from sim.camera import FpvCamera
from sim.world import World

RAY_START_OFFSET = 0.5  # m from the camera; the chaser's collision box reaches 0.4 m


@dataclass(frozen=True)
class TargetView:
    """Ground truth of the target in one frame."""

    box: BoundingBox | None  # true box clipped to the image; None if no pixel of it is in view
    full_box: BoundingBox | None  # unclipped projected box; None if behind the camera
    inside_fraction: float  # area of the box inside the image / full area
    visible_fraction: float  # fraction of the ray-tested outline points not occluded
    depth: float  # along the optical axis, m
    distance: float  # camera centre to target centre, m
    center_inside: bool  # the projected box centre lies in the image

    @property
    def in_view(self) -> bool:
        """Target centre inside the image, in front of the camera, not fully occluded."""
        return self.center_inside and self.visible_fraction > 0.0


class TargetProjector:
    """Projects a target body's outline into the chaser's camera."""

    def __init__(self, camera: FpvCamera, hull_body: np.ndarray, ray_body: np.ndarray,
                 target_body: int) -> None:
        self.camera = camera
        self.hull = hull_body
        self.target_body = target_body
        self._ray_points = ray_body

    def view(self, world: World, cam_pos: np.ndarray, r_wc: np.ndarray,
             target_pos: np.ndarray, target_rot: np.ndarray) -> TargetView:
        cam = self.camera
        k = cam.intrinsics
        distance = float(np.linalg.norm(target_pos - cam_pos))
        pts = target_pos + self.hull @ target_rot.T
        pc = cam.to_camera(pts, cam_pos, r_wc)
        depth = float((target_pos - cam_pos) @ r_wc[:, 2])
        if np.any(pc[:, 2] <= cam.config.near):
            return TargetView(None, None, 0.0, 0.0, depth, distance, False)
        uv = k.project(pc)
        full = BoundingBox(float(uv[:, 0].min()), float(uv[:, 1].min()),
                           float(uv[:, 0].max()), float(uv[:, 1].max()))
        clipped = full.clipped(k.width, k.height)
        inside = clipped.area / full.area if clipped is not None and full.area > 0 else 0.0
        visible = 0.0
        if clipped is not None:
            ends = target_pos + self._ray_points @ target_rot.T
            # start past the chaser's own collision box, which encloses the camera
            dirs = ends - cam_pos
            lengths = np.linalg.norm(dirs, axis=1, keepdims=True)
            starts = cam_pos + dirs * np.minimum(RAY_START_OFFSET / lengths, 0.5)
            hits = world.first_hits(starts, ends)
            visible = sum(h in (-1, self.target_body) for h in hits) / len(hits)
        cu, cv = full.center
        center_inside = 0.0 <= cu <= k.width and 0.0 <= cv <= k.height
        return TargetView(clipped, full, inside, visible, depth, distance, center_inside)


@dataclass(frozen=True)
class DetectorErrorModel:
    """How a detector errs, as a function of the true view.

    Detection probability: ``p_max * sigmoid((size - size50_px) / size_scale_px)``, times
    ``inside_fraction ** border_power`` and ``visible_fraction ** occlusion_power``; ``size`` is
    the geometric mean of the visible box's sides (px). Edge jitter: Gaussian with standard
    deviation ``jitter_px + jitter_frac * size``. False positives: with probability
    ``false_positive_rate`` per frame, a box of random size anywhere; it replaces the true one
    half the time. Confidences of kept detections lie in [threshold + (1 - threshold) / 2, 1].

    Defaults: fitted to the shipped detector (``perception/data/yolo_tiny.pt``) on 1800 rendered
    frames by ``chasebench calibrate-sensing --data data/detector/val --empty
    data/detector/empty`` (hit = confidence >= 0.75 and IoU >= 0.5), rounded. The detector finds
    half of the 3.6 px targets and 96 % from 5 px on; partly visible targets barely lower its hit
    rate (the fitted power is 0.08, from border cases: the frames hold little occlusion).
    """

    size50_px: float = 3.63
    size_scale_px: float = 0.317
    p_max: float = 0.956
    border_power: float = 0.078
    occlusion_power: float = 0.078
    jitter_px: float = 0.52
    jitter_frac: float = 0.018
    false_positive_rate: float = 0.0089
    false_positive_size_px: tuple[float, float] = (6.0, 30.0)
    confidence_threshold: float = DETECTION_THRESHOLD

    def __post_init__(self) -> None:
        check_floats(self)
        if not 0.0 <= self.p_max <= 1.0:
            raise ConfigError(f"sensing.p_max={self.p_max} is invalid: allowed 0 <= p_max <= 1")
        if not 0.0 <= self.false_positive_rate <= 1.0:
            raise ConfigError(f"sensing.false_positive_rate={self.false_positive_rate}: allowed [0, 1]")
        if not 0.0 < self.confidence_threshold < 1.0:
            raise ConfigError(f"sensing.confidence_threshold={self.confidence_threshold}: allowed (0, 1)")
        if not self.size_scale_px > 0:
            raise ConfigError(f"sensing.size_scale_px={self.size_scale_px} is invalid: allowed > 0")

    def detect_probability(self, view: TargetView) -> float:
        if view.box is None:
            return 0.0
        z = (view.box.size - self.size50_px) / self.size_scale_px
        p = self.p_max / (1.0 + math.exp(-z)) if z > -50 else 0.0
        return p * view.inside_fraction**self.border_power * view.visible_fraction**self.occlusion_power


class ProjectedPerception:
    """A detector stand-in driven by the true view and a seeded generator."""

    source = "projected"
    needs_frame = False

    def __init__(self, model: DetectorErrorModel, width: int, height: int) -> None:
        self.model = model
        self.width, self.height = width, height
        self._rng = np.random.default_rng(0)

    def reset(self, rng: np.random.Generator) -> None:
        self._rng = rng

    def detect(self, view: TargetView) -> Detection | None:
        m, rng = self.model, self._rng
        # a fixed number of draws per frame, whatever happens, keeps the streams aligned
        u_detect, u_conf, u_fp, u_swap = rng.uniform(size=4)
        noise = rng.standard_normal(4)
        fp_draw = rng.uniform(size=3)
        p = m.detect_probability(view)
        det = None
        if view.box is not None and u_detect < p:
            b = view.box
            sigma = m.jitter_px + m.jitter_frac * b.size
            x0, y0 = float(b.xmin + sigma * noise[0]), float(b.ymin + sigma * noise[1])
            x1, y1 = float(b.xmax + sigma * noise[2]), float(b.ymax + sigma * noise[3])
            box = BoundingBox(min(x0, x1), min(y0, y1), max(x0, x1), max(y0, y1)).clipped(self.width, self.height)
            if box is not None:
                conf = float(m.confidence_threshold + (1.0 - m.confidence_threshold) * (0.5 + 0.5 * p * u_conf))
                det = Detection(box, min(conf, 1.0), self.source)
        if u_fp < m.false_positive_rate and (det is None or u_swap < 0.5):
            lo, hi = m.false_positive_size_px
            s = float(lo + (hi - lo) * fp_draw[0])
            x = float(fp_draw[1]) * max(self.width - s, 1.0)
            y = float(fp_draw[2]) * max(self.height - s, 1.0)
            det = Detection(BoundingBox(x, y, x + s, y + 0.4 * s), m.confidence_threshold, self.source)
        return det
