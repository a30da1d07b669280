"""``YoloKcfTracker``: the paper's YOLO-KCF flowchart (its Fig. 2), step by step.

1. Without an active filter, YOLO runs; a box at or above the confidence threshold is accepted and
   (re)trains KCF. Without one there is no detection: the last estimate is propagated with the
   velocity estimate (``predicted``), and YOLO runs again on the next frame.
2. With an active filter, KCF gives ``u_KCF`` on each frame. Two checks validate it:
   - physics: ``||u_KCF - u_P|| < P_T``, ``u_P`` the position predicted from the velocity
     estimated from the last two accepted positions;
   - confidence: the APCE of the response map ``> A_T``.
3. Both hold: accept, update the velocity estimate and the filter, keep using KCF.
4. Either fails: YOLO runs as in 1 (accept and retrain, or no detection and drop the filter).

Thresholds (``PipelineConfig``), set on the development sequences (``data/detector/dev``, seed
800000), never on the evaluation set:
- ``P_T = max(physics_px, physics_box_factor * box diagonal)``: 16 px or 1.5 box diagonals,
  whichever is larger, so a close target or a shaking camera is not rejected for moving as it
  really does (a 2-point velocity is noisy: 12 px / 1 diagonal rejected 23 % of good KCF frames).
- ``A_T = max(apce_min, apce_ratio * running mean of accepted APCE)``, the mean an exponential one
  over ``apce_window`` frames restarted at each (re)training; for the first ``apce_warmup`` frames
  ``apce_min`` alone. The floor matters: without it a drifting filter drags the recent mean, and
  with it the threshold, down with it (seen: 5.0 falling to 1.8 over ten drifting frames).
  Relative and recent, because APCE depends on the target's size and on what is behind it: a
  17 px drone in a 60 px window gave a median 13 on target (5 over ground texture at the 5th
  percentile), 5 once the filter had drifted off by 4 px or more. The first
  KCF frame after each (re)training is left out of the mean: its peak is artificially sharp.
- The velocity is the displacement between the last two accepted positions over the frames
  between them (``velocity_smoothing`` 0, the paper's estimate; > 0 blends in the previous one).
- ``search_at_prediction`` (off: the paper's flowchart searches where the target last was): KCF
  searches around ``u_P`` instead. Measured both ways: in the closed loop (PID, nominal, seeds
  5000-5005) it kept one more XY episode to the end; on the development sequences, whose operator
  shake makes the two-point velocity noisy, it raised the centre RMSE from 7 to 58 px.
A KCF result's confidence is ``min(1, APCE / running mean)``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from perception.box import BoundingBox, Detection
from perception.detector import Detector
from perception.kcf import Kcf, KcfConfig, KcfResult
from perception.tracking import DEFAULT_THRESHOLD, Tracker, to_gray


@dataclass(frozen=True)
class PipelineConfig:
    """``threshold``: YOLO's confidence threshold (in the env it is ``detector.threshold``)."""

    threshold: float = DEFAULT_THRESHOLD
    physics_px: float = 16.0
    physics_box_factor: float = 1.5
    apce_ratio: float = 0.4
    apce_min: float = 5.0
    apce_warmup: int = 3
    apce_window: int = 10
    velocity_smoothing: float = 0.0
    search_at_prediction: bool = False

    def __post_init__(self) -> None:
        if not 0 < self.threshold < 1:
            raise ValueError(f"pipeline.threshold={self.threshold} is invalid: allowed (0, 1)")
        if self.physics_px <= 0 or self.apce_ratio <= 0 or self.apce_min < 0:
            raise ValueError("pipeline thresholds physics_px, apce_ratio must be > 0 and apce_min >= 0")
        if not 0 <= self.velocity_smoothing < 1:
            raise ValueError(f"pipeline.velocity_smoothing={self.velocity_smoothing}: allowed [0, 1)")


class YoloKcfTracker(Tracker):
    name = "yolo_kcf"

    def __init__(self, detector: Detector, config: PipelineConfig | None = None,
                 kcf: KcfConfig | Kcf | None = None) -> None:
        super().__init__()
        self.detector = detector
        self.config = config or PipelineConfig()
        self.kcf = kcf if hasattr(kcf, "detect") else Kcf(kcf)  # any object with init/detect/update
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
        self._apce_mean, self._apce_n = 0.0, 0
        self.predicted: BoundingBox | None = None
        self.last_result = None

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
    def update(self, frame: np.ndarray) -> Detection | None:
        gray = to_gray(frame)
        self._gap += 1
        self.last_result = None
        self.last_apce = math.nan
        if self._active:
            u_p = self.prediction()
            res = self.kcf.detect(gray, center=u_p if self.config.search_at_prediction else None)
            self.last_result = res
            self.last_apce = res.apce
            u_kcf = np.array(res.box.center)
            physics_ok = float(np.linalg.norm(u_kcf - u_p)) < self.physics_threshold()
            apce_ok = res.apce > self.apce_threshold()
            if physics_ok and apce_ok:
                self.kcf.update(gray, res.box)
                self._accept(res.box)
                self._since_init += 1
                if self._since_init > 1:
                    self._apce_n += 1
                    a = max(1.0 / self._apce_n, 1.0 / self.config.apce_window)
                    self._apce_mean += a * (res.apce - self._apce_mean)
                self.stats["kcf_accepts"] += 1
                mean = self._apce_mean
                return Detection(res.box, min(1.0, res.apce / mean) if mean > 0 else 1.0, "kcf")
            self.stats["rejected_physics" if not physics_ok else "rejected_apce"] += 1
            if not physics_ok and not apce_ok:
                self.stats["rejected_both"] += 1
        return self._detect(frame, gray)

    def _detect(self, frame: np.ndarray, gray: np.ndarray) -> Detection | None:
        self.stats["yolo_calls"] += 1
        det = self.detector.best(frame, self.config.threshold)
        if det is None:
            self.stats["misses"] += 1
            self._active = False
            self._propagate()
            return None
        self.stats["yolo_accepts"] += 1
        self.kcf.init(gray, det.box)
        self._active = True
        self._since_init = 0
        self._apce_mean, self._apce_n = 0.0, 0
        self._accept(det.box)
        return det
