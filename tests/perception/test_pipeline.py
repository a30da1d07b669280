"""The YOLO-KCF state machine on scripted detector and filter stubs: every branch of the flowchart."""

import numpy as np
import pytest

from perception.box import BoundingBox, Detection
from perception.detector import Detector
from perception.kcf import KcfResult
from perception.pipeline import PipelineConfig, YoloKcfTracker
from perception.tracking import KcfTracker, YoloTracker

FRAME = np.zeros((120, 160, 3), np.uint8)


def box_at(x: float, y: float, size: float = 10.0) -> BoundingBox:
    return BoundingBox(x - size / 2, y - size / 2, x + size / 2, y + size / 2)


class ScriptedDetector(Detector):
    def __init__(self, script):
        self.script = list(script)
        self.calls = 0

    def detect(self, image):
        self.calls += 1
        item = self.script.pop(0)
        return [] if item is None else [Detection(item[0], item[1], "yolo")]


class ScriptedKcf:
    def __init__(self, script):
        self.script = list(script)
        self.inits, self.updates, self.detects = [], [], 0

    def init(self, gray, box):
        self.inits.append(box)

    def detect(self, gray, center=None):
        self.detects += 1
        box, apce = self.script.pop(0)
        return KcfResult(box, np.zeros((4, 4)), 1.0, apce, 10.0)

    def update(self, gray, box):
        self.updates.append(box)


def test_every_branch_of_the_flowchart():
    cfg = PipelineConfig(physics_px=12.0, physics_box_factor=0.0, apce_min=10.0, apce_warmup=100)
    det = ScriptedDetector([(box_at(50, 50), 0.9),  # frame 0: YOLO initialises
                            (box_at(90, 50), 0.95),  # frame 3: after a physics rejection
                            None,  # frame 4: after an APCE rejection, YOLO misses
                            (box_at(70, 52), 0.6),  # frame 5: below the threshold -> no detection
                            (box_at(72, 52), 0.8)])  # frame 6: re-acquired, KCF re-initialised
    kcf = ScriptedKcf([(box_at(52, 50), 30.0),  # frame 1: both checks pass
                       (box_at(54, 50), 30.0),  # frame 2: pass; velocity 2 px/frame
                       (box_at(80, 50), 30.0),  # frame 3: 24 px from the predicted 56 -> physics fails
                       (box_at(125, 50), 3.0)])  # frame 4: near u_P = 90 + 36, but APCE 3 < 10
    tr = YoloKcfTracker(det, cfg, kcf)
    out = [tr.update(FRAME) for _ in range(7)]
    assert [o.source if o else None for o in out] == ["yolo", "kcf", "kcf", "yolo", None, None, "yolo"]
    assert kcf.detects == 4  # no KCF on frames 5 and 6: the filter was dropped after the miss
    assert len(kcf.inits) == 3 and kcf.inits[-1] == box_at(72, 52)
    assert len(kcf.updates) == 2
    assert tr.stats["rejected_physics"] == 1 and tr.stats["rejected_apce"] == 1
    assert tr.stats["yolo_calls"] == 5 and tr.stats["kcf_accepts"] == 2 and tr.stats["misses"] == 2
    assert all(o.confidence >= 0.75 for o in out if o and o.source == "yolo")


def test_no_detection_propagates_the_last_estimate_with_its_velocity():
    det = ScriptedDetector([(box_at(50, 50), 0.9), None, None])
    kcf = ScriptedKcf([(box_at(53, 51), 30.0), (box_at(90, 90), 1.0)])
    tr = YoloKcfTracker(det, PipelineConfig(physics_box_factor=0.0), kcf)
    tr.update(FRAME)
    tr.update(FRAME)  # accepted at (53, 51): velocity (3, 1) per frame
    assert tr.update(FRAME) is None  # KCF rejected, YOLO misses
    assert tr.predicted.center == pytest.approx((56, 52))
    assert tr.update(FRAME) is None
    assert tr.predicted.center == pytest.approx((59, 53))


def test_physics_threshold_scales_with_the_box():
    cfg = PipelineConfig()
    tr = YoloKcfTracker(ScriptedDetector([(box_at(50, 50, 40.0), 0.9)]), cfg, ScriptedKcf([]))
    tr.update(FRAME)
    assert tr.physics_threshold() == pytest.approx(cfg.physics_box_factor * np.hypot(40, 40))


def test_yolo_and_kcf_baselines():
    yolo = YoloTracker(ScriptedDetector([(box_at(50, 50), 0.9), (box_at(50, 50), 0.5)]))
    assert yolo.update(FRAME).source == "yolo" and yolo.update(FRAME) is None
    kcf_only = KcfTracker(ScriptedDetector([None, (box_at(50, 50), 0.9)]))
    assert kcf_only.update(FRAME) is None
    assert kcf_only.update(FRAME).source == "yolo"
    frame = (np.random.default_rng(0).uniform(0, 255, FRAME.shape)).astype(np.uint8)
    assert kcf_only.update(frame).source == "kcf"  # never checked, never re-detects
    assert kcf_only.stats["yolo_calls"] == 2
