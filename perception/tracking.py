"""The tracker interface and the two baselines of the paper's perception study.

A ``Tracker`` turns a stream of frames into one valid target box per frame, or None. Every
result carries its source ("yolo", "kcf") and confidence; ``stats`` counts what the tracker did:
``yolo_calls`` frames on which the detector ran, of them ``yolo_frame_calls`` over the whole frame
(``yolo_region_calls``: the pipeline's detector runs on a region), ``kcf_accepts`` KCF boxes
used, ``misses`` frames on which the detector found no valid box.
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from collections import Counter

import numpy as np

from perception.box import Detection
from perception.detector import DETECTION_THRESHOLD, Detector
from perception.kcf import Kcf, KcfConfig
from perception.pixels import Pixels


class Tracker(ABC):
    name = "tracker"

    def __init__(self) -> None:
        self.stats: Counter[str] = Counter()
        self.last_apce = math.nan  # KCF's APCE on the latest frame, NaN when KCF did not run

    def reset(self) -> None:
        """Forget the target (a new episode or sequence)."""
        self.stats = Counter()
        self.last_apce = math.nan

    @abstractmethod
    def update(self, frame: np.ndarray) -> Detection | None:
        """The target in this RGB frame, or None when there is no valid detection."""

    #: whether ``update_pixels`` takes a ``motion`` (a ``perception.camera_motion.CameraMotion``)
    accepts_motion = False

    def update_pixels(self, pixels: Pixels) -> Detection | None:
        """``update`` on a frame rendered where it is read: this default asks for the whole frame; a
        tracker that names the regions it reads overrides it (``perception.pixels``)."""
        return self.update(pixels.whole())


class YoloTracker(Tracker):
    """The detector on every frame; a box counts when its confidence reaches the threshold."""

    name = "yolo"

    def __init__(self, detector: Detector, threshold: float = DETECTION_THRESHOLD) -> None:
        super().__init__()
        self.detector, self.threshold = detector, threshold

    def update(self, frame: np.ndarray) -> Detection | None:
        self.stats["yolo_calls"] += 1
        self.stats["yolo_frame_calls"] += 1
        det = self.detector.best(frame, self.threshold)
        self.stats["yolo_accepts" if det else "misses"] += 1
        return det


class KcfTracker(Tracker):
    """The paper's "KCF" baseline: the detector until the first valid box, then KCF alone, unchecked.

    Without a detector to fall back on it follows whatever its window holds, which is how the
    paper saw it drift (207 px mean RMSE).
    """

    name = "kcf"

    def __init__(self, detector: Detector, threshold: float = DETECTION_THRESHOLD,
                 config: KcfConfig | None = None) -> None:
        super().__init__()
        self.detector, self.threshold = detector, threshold
        self.kcf = Kcf(config)
        self._active = False

    def reset(self) -> None:
        super().reset()
        self._active = False

    def update(self, frame: np.ndarray) -> Detection | None:
        self.last_apce = math.nan
        if not self._active:
            self.stats["yolo_calls"] += 1
            self.stats["yolo_frame_calls"] += 1
            det = self.detector.best(frame, self.threshold)
            if det is None:
                self.stats["misses"] += 1
                return None
            self.kcf.init(frame, det.box)
            self._active = True
            self.stats["yolo_accepts"] += 1
            return det
        res = self.kcf.detect(frame)
        self.last_apce = res.apce
        self.kcf.update(frame, res.box)
        self.stats["kcf_accepts"] += 1
        return Detection(res.box, 1.0, "kcf")
