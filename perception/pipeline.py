"""``YoloKcfTracker``: the paper's YOLO-KCF flowchart (its Fig. 2), step by step.

1. Without an active filter, YOLO runs; a box at or above the confidence threshold is accepted and
   (re)trains KCF. Without one there is no detection: the last estimate is propagated with the
   velocity estimate (``predicted``), and YOLO runs again on the next frame.
2. With an active filter, KCF gives ``u_KCF`` on each frame. Checks validate it:
   - physics: ``||u_KCF - u_P|| < P_T``, ``u_P`` the position predicted from the velocity
     estimated from the last two accepted positions;
   - confidence: the APCE of the response map ``> A_T``;
   - appearance (chasebench's addition, off in ``PipelineConfig.paper()``): the normalised
     cross-correlation of KCF's box with the box YOLO last accepted ``>= appearance_min``.
3. All hold: accept, update the velocity estimate and the filter, keep using KCF.
4. Any fails: YOLO runs as in 1 (accept and retrain, or no detection and drop the filter). By
   default it first looks in a region around ``u_P`` (chasebench's addition, ``redetect_side``;
   full frame in ``paper()``), and over the whole frame only when the region holds no valid box.

Thresholds (``PipelineConfig``): ``P_T = max(physics_px, physics_box_factor * box diagonal)``;
``A_T = max(apce_min, apce_ratio * running mean of accepted APCE)``, the mean an exponential one over
``apce_window`` frames restarted at each (re)training (``apce_min`` alone for the first
``apce_warmup`` frames); ``appearance_min`` on the NCC; ``redetect_side`` for the region. How each
was set, on the development sequences only, and what was measured on the way:
``docs/concepts/perception.md``.
A KCF result's confidence is ``min(1, APCE / running mean)``.

It reads frames through ``perception.pixels`` (``update_pixels``): before each read it names the
rectangle, and on a KCF frame it first names one rectangle for the search window and the update
window at the predicted centre ``u_P``, grown by ``UPDATE_MARGIN_PX`` (4 px), so a region renderer
draws one region on most frames. Growing it by the whole physics threshold instead, so that every
accepted result fell inside, drew 1.8x the pixels for the same 1.22 renders a step and made the
full pipeline 11-15 % slower (``benchmarks/sim_speed.py``'s flights, PID, 2000 steps; a 0 px margin
took 1.62 renders a step). Only a whole-frame search asks for the whole frame.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Any, cast

import numpy as np

from perception.box import BoundingBox, Detection
from perception.camera_motion import CameraMotion
from perception.confidence import Template, box_patch, patch_rect
from perception.detector import DETECTION_THRESHOLD, Detector
from perception.finite_floats import check_floats
from perception.kcf import Kcf, KcfConfig, KcfResult
from perception.pixels import Pixels, WholeFrame
from perception.tracking import Tracker

ROI_ALIGN = 16  # the detector's input is padded to a multiple of its largest stride
UPDATE_MARGIN_PX = 4.0


@dataclass(frozen=True)
class PipelineConfig:
    """``threshold``: YOLO's confidence threshold (in the env it is ``detector.threshold``).

    ``appearance_min = -1`` turns the appearance check off; ``redetect_side = 0`` makes every
    re-detection search the whole frame. ``ego_motion``: the env passes the camera's motion between
    processed frames (the tracker uses any motion it is given; a tracker that takes none ignores it).
    ``verify_every = N > 0``: every N-th KCF frame after a (re)training that passes the checks is
    verified by YOLO as if rejected (region first), a bound on how long a drifted filter can go unseen;
    ``verify_side > 0`` is the side of that region, centred on the box that passed (0: a rejection's
    region, sized to cover the physics threshold); an empty square falls back to the whole frame.
    ``lost_search_every = K > 1``: once ``lost_search_after`` searches running have found nothing
    (the target has left the view), the whole frame is searched on every K-th frame only, and the
    frames between search the region around the propagated prediction (where a target that left
    the view re-enters), a compute budget for a lost target.
    All three are on by default, as chosen on the development sequences and checked in the closed
    loop (``docs/concepts/perception.md``).
    ``PipelineConfig.paper()`` is the published flowchart: no appearance check, whole-frame
    re-detection, no camera motion, no verification; ``PipelineConfig.previous()`` adds the
    appearance check and region re-detection to it, still without camera motion, verification or
    the lost-target search budget.
    """

    threshold: float = DETECTION_THRESHOLD
    physics_px: float = 16.0
    physics_box_factor: float = 1.5
    apce_ratio: float = 0.4
    apce_min: float = 5.0
    apce_warmup: int = 3
    apce_window: int = 10
    appearance_min: float = 0.5
    appearance_pad: int = 2
    redetect_side: int = 96
    redetect_factor: float = 3.0
    velocity_smoothing: float = 0.0
    search_at_prediction: bool = False
    ego_motion: bool = True
    verify_every: int = 7
    verify_side: int = 96
    lost_search_after: int = 3
    lost_search_every: int = 2

    def __post_init__(self) -> None:
        check_floats(self)
        if not 0 < self.threshold < 1:
            raise ValueError(f"pipeline.threshold={self.threshold} is invalid: allowed (0, 1)")
        if self.physics_px <= 0 or self.apce_ratio <= 0 or self.apce_min < 0:
            raise ValueError("pipeline thresholds physics_px, apce_ratio must be > 0 and apce_min >= 0")
        if not -1 <= self.appearance_min <= 1:
            raise ValueError(f"pipeline.appearance_min={self.appearance_min} is invalid: allowed [-1, 1]")
        if self.appearance_pad < 0:
            raise ValueError(f"pipeline.appearance_pad={self.appearance_pad} is invalid: allowed >= 0")
        if self.redetect_side < 0 or self.redetect_factor <= 0:
            raise ValueError(f"pipeline.redetect_side={self.redetect_side}, redetect_factor="
                             f"{self.redetect_factor}: allowed side >= 0 (0: whole frame) and factor > 0")
        if self.verify_every < 0:
            raise ValueError(f"pipeline.verify_every={self.verify_every} is invalid: allowed >= 0 (0: never)")
        if self.verify_side < 0:
            raise ValueError(f"pipeline.verify_side={self.verify_side} is invalid: allowed >= 0 "
                             "(0: a rejection's region)")
        if self.lost_search_after < 0 or self.lost_search_every < 1:
            raise ValueError(f"pipeline.lost_search_after={self.lost_search_after}, lost_search_every="
                             f"{self.lost_search_every}: allowed after >= 0 and every >= 1 (1: every frame)")
        if not 0 <= self.velocity_smoothing < 1:
            raise ValueError(f"pipeline.velocity_smoothing={self.velocity_smoothing}: allowed [0, 1)")

    @classmethod
    def paper(cls, **overrides: Any) -> PipelineConfig:
        """The paper's flowchart as published: physics and APCE checks, whole-frame re-detection."""
        return replace(cls.previous(appearance_min=-1.0, redetect_side=0), **overrides)

    @classmethod
    def previous(cls, **overrides: Any) -> PipelineConfig:
        """The appearance check and region re-detection, without camera motion, verification or the
        lost-target search budget."""
        return replace(cls(ego_motion=False, verify_every=0, lost_search_every=1), **overrides)


class YoloKcfTracker(Tracker):
    name = "yolo_kcf"
    accepts_motion = True

    def __init__(self, detector: Detector, config: PipelineConfig | None = None,
                 kcf: KcfConfig | Kcf | None = None) -> None:
        super().__init__()
        self.detector = detector
        self.config = config or PipelineConfig()
        # any object with Kcf's init/detect/update/read_rect and box, or a Kcf built from a config
        self.kcf: Kcf = cast(Kcf, kcf) if hasattr(kcf, "detect") else Kcf(cast(KcfConfig | None, kcf))
        self.last_result: KcfResult | None = None
        self.reset()

    def reset(self) -> None:
        super().reset()
        self._active = False
        self._anchor: np.ndarray | None = None  # last accepted centre
        self._gap = 0  # frames since then
        self._velocity = np.zeros(2)  # px per frame
        self._size = (0.0, 0.0)
        self._since_init = 0
        self._misses = 0  # searches running that found nothing (the target is lost)
        self._apce_mean, self._apce_n = 0.0, 0
        self._template: Template | None = None
        self.predicted: BoundingBox | None = None
        self.last_result = None
        self.last_appearance = math.nan

    # ------------------------------------------------------------------ checks
    def physics_threshold(self) -> float:
        return max(self.config.physics_px, self.config.physics_box_factor * math.hypot(*self._size))

    def apce_threshold(self) -> float:
        c = self.config
        if self._apce_n < c.apce_warmup:
            return c.apce_min
        return max(c.apce_min, c.apce_ratio * self._apce_mean)

    def prediction(self) -> np.ndarray | None:
        """``u_P``: the last accepted centre moved on by the velocity estimate."""
        return None if self._anchor is None else self._anchor + self._velocity * self._gap

    def appearance(self, frame: np.ndarray | Pixels, box: BoundingBox) -> float:
        """NCC of ``box`` against the box YOLO last accepted (1 when the check is off)."""
        if self.config.appearance_min <= -1 or self._template is None:
            return 1.0
        px = WholeFrame(frame) if isinstance(frame, np.ndarray) else frame
        px.need(*patch_rect(box, self.config.appearance_pad))
        return self._template.ncc(box_patch(px.rgb, box, self.config.appearance_pad))

    def _kcf_rect(self, center: tuple[float, float], u_p: np.ndarray) -> tuple[float, float, float, float]:
        """The rectangle a KCF frame names first: the search window at ``center`` and the update
        window at ``u_p`` grown by ``UPDATE_MARGIN_PX``, where most accepted results land (an accepted
        result farther from ``u_p`` names its update window again, a second, small render)."""
        x0, y0, x1, y1 = self.kcf.read_rect(center)
        m = UPDATE_MARGIN_PX
        a0, b0, a1, b1 = self.kcf.read_rect((float(u_p[0]), float(u_p[1])))
        return min(x0, a0 - m), min(y0, b0 - m), max(x1, a1 + m), max(y1, b1 + m)

    # ------------------------------------------------------------------ state updates
    def _accept(self, box: BoundingBox) -> None:
        center = np.array(box.center)
        if self._anchor is not None and self._gap > 0:
            a = self.config.velocity_smoothing
            self._velocity = a * self._velocity + (1 - a) * (center - self._anchor) / self._gap
        self._anchor, self._gap = center, 0
        self._size = (box.width, box.height)
        self.predicted = None

    def _propagate(self) -> None:
        """No valid detection: carry the last estimate forward with its velocity."""
        u_p = self.prediction()
        if u_p is None:
            return
        w, h = self._size
        self.predicted = BoundingBox(u_p[0] - w / 2, u_p[1] - h / 2, u_p[0] + w / 2, u_p[1] + h / 2)

    # ------------------------------------------------------------------ the flowchart
    def update(self, frame: np.ndarray, motion: CameraMotion | None = None) -> Detection | None:
        return self.update_pixels(WholeFrame(frame), motion)

    def compensate(self, motion: CameraMotion) -> None:
        """Re-express what the tracker remembers in this frame's pixels: the last accepted centre, the
        velocity (the target's own image motion, so the physics check no longer sees the camera's) and
        the filter's position, where KCF searches next."""
        box = self.kcf.box if self._active else None
        points: list[np.ndarray | tuple[float, float]] = (
            [] if self._anchor is None else [self._anchor, self._anchor + self._velocity])
        if box is not None:
            points.append(box.center)
        if points:
            warped = motion.warp(np.array(points))  # one call: the warp's cost is per call, not per point
            if self._anchor is not None:
                self._anchor, self._velocity = warped[0], warped[1] - warped[0]
            if box is not None:
                (cx, cy), w, h = warped[-1], box.width, box.height
                self.kcf.box = BoundingBox(cx - w / 2, cy - h / 2, cx + w / 2, cy + h / 2)
        self.stats["ego_motion_frames"] += 1

    def update_pixels(self, px: Pixels, motion: CameraMotion | None = None) -> Detection | None:
        """One frame; with ``motion`` (the camera's since the previous frame) the tracker first
        compensates for it. Without, it is the flowchart exactly."""
        if motion is not None:
            self.compensate(motion)
        self._gap += 1
        self.last_result = None
        self.last_apce = self.last_appearance = math.nan
        if not self._active:
            c = self.config
            late = self._misses - c.lost_search_after
            if late > 0 and late % c.lost_search_every:
                self.stats["region_only_searches"] += 1
                return self._detect(px, self.prediction(), whole_frame=False)
            return self._detect(px, None)
        u_p = self.prediction()
        assert u_p is not None and self.kcf.box is not None  # an active filter has a position to predict from
        center = (float(u_p[0]), float(u_p[1])) if self.config.search_at_prediction else self.kcf.box.center
        px.need(*self._kcf_rect(center, u_p))
        px.need(*self.kcf.read_rect(center))
        res = self.kcf.detect(px.rgb, center=center)
        self.last_result = res
        self.last_apce = res.apce
        (bx, by), (px_, py_) = res.box.center, u_p.tolist()
        physics_ok = math.hypot(bx - px_, by - py_) < self.physics_threshold()
        apce_ok = res.apce > self.apce_threshold()
        self.last_appearance = self.appearance(px, res.box)
        appearance_ok = self.last_appearance >= self.config.appearance_min
        n = self.config.verify_every
        if physics_ok and apce_ok and appearance_ok and n and (self._since_init + 1) % n == 0:
            self.stats["verifications"] += 1
            return self._detect(px, np.array(res.box.center), side=self.config.verify_side)
        if physics_ok and apce_ok and appearance_ok:
            px.need(*self.kcf.read_rect(res.box.center))
            self.kcf.update(px.rgb, res.box)
            self._accept(res.box)
            self._since_init += 1
            if self._since_init > 1:
                self._apce_n += 1
                a = max(1.0 / self._apce_n, 1.0 / self.config.apce_window)
                self._apce_mean += a * (res.apce - self._apce_mean)
            self.stats["kcf_accepts"] += 1
            mean = self._apce_mean
            return Detection(res.box, min(1.0, res.apce / mean) if mean > 0 else 1.0, "kcf")
        failed = [n for n, ok in (("physics", physics_ok), ("apce", apce_ok), ("appearance", appearance_ok))
                  if not ok]
        self.stats[f"rejected_{failed[0]}"] += 1
        if len(failed) > 1:
            self.stats["rejected_several"] += 1
        return self._detect(px, u_p)

    def redetect_region(self, frame_shape: tuple[int, ...], center: np.ndarray, side: int = 0
                        ) -> tuple[int, int, int] | None:
        """(x0, y0, side) of the square YOLO searches first after a rejection (or of ``side``, a
        verification's), inside the frame; None when it would not be smaller than the frame."""
        c = self.config
        wanted = side or max(c.redetect_side, c.redetect_factor * (self.physics_threshold() + max(self._size)))
        side = int(ROI_ALIGN * math.ceil(wanted / ROI_ALIGN))
        h, w = frame_shape[:2]
        if c.redetect_side == 0 or side >= min(h, w):
            return None
        x0 = int(min(max(center[0] - side / 2, 0), w - side) + 0.5)
        y0 = int(min(max(center[1] - side / 2, 0), h - side) + 0.5)
        return x0, y0, side

    def _best_in_region(self, px: Pixels, region: tuple[int, int, int]) -> Detection | None:
        """YOLO on the region; its box in frame pixels, None if absent or cut by the region's edge."""
        x0, y0, side = region
        self.stats["yolo_region_calls"] += 1
        px.need(x0, y0, x0 + side - 1, y0 + side - 1)
        frame = px.rgb
        det = self.detector.best(np.ascontiguousarray(frame[y0:y0 + side, x0:x0 + side]), self.config.threshold)
        if det is None:
            return None
        b = det.box
        h, w = frame.shape[:2]
        cut = ((b.xmin <= 1 and x0 > 0) or (b.ymin <= 1 and y0 > 0)
               or (b.xmax >= side - 1 and x0 + side < w) or (b.ymax >= side - 1 and y0 + side < h))
        if cut:
            return None
        return Detection(BoundingBox(b.xmin + x0, b.ymin + y0, b.xmax + x0, b.ymax + y0), det.confidence, det.source)

    def _detect(self, px: Pixels, near: np.ndarray | None, whole_frame: bool = True, side: int = 0
                ) -> Detection | None:
        """YOLO: the region around ``near`` first (``side``: its side, 0 for a rejection's), then
        (unless not ``whole_frame``) the whole frame."""
        region = None if near is None else self.redetect_region(px.rgb.shape, near, side)
        if region is not None or whole_frame:
            self.stats["yolo_calls"] += 1
        det = None if region is None else self._best_in_region(px, region)
        if det is None and whole_frame:
            self.stats["yolo_frame_calls"] += 1
            det = self.detector.best(px.whole(), self.config.threshold)
        if det is None:
            self.stats["misses"] += 1
            self._misses += 1
            self._active = False
            self._propagate()
            return None
        self.stats["yolo_accepts"] += 1
        self._misses = 0
        px.need(*self.kcf.read_rect(det.box.center, det.box))
        px.need(*patch_rect(det.box, self.config.appearance_pad))
        self.kcf.init(px.rgb, det.box)
        self._active = True
        self._since_init = 0
        self._apce_mean, self._apce_n = 0.0, 0
        self._template = Template(box_patch(px.rgb, det.box, self.config.appearance_pad))
        self._accept(det.box)
        return det
