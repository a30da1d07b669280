"""The YOLO-KCF state machine on scripted detector and filter stubs: every branch of the flowchart,
the appearance check and the region re-detection."""

from dataclasses import replace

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
        self.shapes = []

    def detect(self, image):
        self.calls += 1
        self.shapes.append(image.shape[:2])
        item = self.script.pop(0)
        return [] if item is None else [Detection(item[0], item[1], "yolo")]


class ScriptedKcf:
    def __init__(self, script):
        self.script = list(script)
        self.inits, self.updates, self.detects = [], [], 0

        self.box = None

    def init(self, gray, box):
        self.inits.append(box)
        self.box = box

    def read_rect(self, center, box=None):
        return center[0] - 24, center[1] - 24, center[0] + 24, center[1] + 24

    def detect(self, gray, center=None):
        self.detects += 1
        box, apce = self.script.pop(0)
        return KcfResult(box, np.zeros((4, 4)), 1.0, apce)

    def update(self, gray, box):
        self.updates.append(box)
        self.box = box


def test_every_branch_of_the_flowchart():
    cfg = PipelineConfig.paper(physics_px=12.0, physics_box_factor=0.0, apce_min=10.0, apce_warmup=100)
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
    assert det.shapes == [FRAME.shape[:2]] * 5  # the paper's re-detections search the whole frame


def test_no_detection_propagates_the_last_estimate_with_its_velocity():
    det = ScriptedDetector([(box_at(50, 50), 0.9), None, None])
    kcf = ScriptedKcf([(box_at(53, 51), 30.0), (box_at(90, 90), 1.0)])
    tr = YoloKcfTracker(det, PipelineConfig.paper(physics_box_factor=0.0), kcf)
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


def drone_frame(x: float, y: float) -> np.ndarray:
    """Textured sky with a dark 10 px cross-shaped "drone" centred at (x, y)."""
    rng = np.random.default_rng(3)
    frame = rng.uniform(150, 200, FRAME.shape).astype(np.uint8)
    xi, yi = round(x), round(y)
    frame[yi - 5:yi + 5, xi - 1:xi + 2] = 20
    frame[yi - 1:yi + 2, xi - 5:xi + 5] = 20
    return frame


def test_appearance_check_rejects_a_box_that_slid_off_the_target():
    """KCF's box 6 px beside the drone holds sky texture: its NCC against YOLO's box is near 0,
    far below 0.5; on the drone it is 1 (the same pixels), so only the off-target box is rejected."""
    frame = drone_frame(60, 60)
    cfg = replace(PipelineConfig(), redetect_side=0, physics_px=50.0)
    det = ScriptedDetector([(box_at(60, 60), 0.9), (box_at(60, 60), 0.9)])
    kcf = ScriptedKcf([(box_at(60, 60), 30.0), (box_at(66, 60), 30.0)])
    tr = YoloKcfTracker(det, cfg, kcf)
    assert tr.update(frame).source == "yolo"
    assert tr.update(frame).source == "kcf" and tr.last_appearance == pytest.approx(1.0)
    assert tr.update(frame).source == "yolo"
    assert tr.last_appearance < 0.3
    assert tr.stats["rejected_appearance"] == 1 and tr.stats["kcf_accepts"] == 1


def test_paper_config_turns_the_appearance_check_off():
    frame = drone_frame(60, 60)
    det = ScriptedDetector([(box_at(60, 60), 0.9)])
    kcf = ScriptedKcf([(box_at(66, 60), 30.0)])
    tr = YoloKcfTracker(det, PipelineConfig.paper(physics_px=50.0), kcf)
    tr.update(frame)
    assert tr.update(frame).source == "kcf"  # the same off-target box passes the paper's two checks


def test_region_redetection_searches_near_the_prediction_first():
    """After a rejection YOLO gets a 96 px square around u_P (here clipped at the frame's left
    edge); its box comes back in frame pixels. An empty region falls back to the whole frame on
    the same frame."""
    cfg = PipelineConfig(appearance_min=-1.0, physics_px=12.0, physics_box_factor=0.0, apce_min=10.0,
                         apce_warmup=100)
    det = ScriptedDetector([(box_at(30, 50), 0.9),  # frame 0: whole frame
                            (box_at(40, 48), 0.9),  # frame 1: region x 0-96, y 2-98: (40, 50) in the frame
                            None,  # frame 2: region empty...
                            (box_at(120, 60), 0.9)])  # ...so the whole frame
    kcf = ScriptedKcf([(box_at(80, 50), 30.0), (box_at(40, 50), 3.0)])
    tr = YoloKcfTracker(det, cfg, kcf)
    tr.update(FRAME)
    assert tr.redetect_region(FRAME.shape, tr.prediction()) == (0, 2, 96)
    out = tr.update(FRAME)  # physics rejects (80, 50): 50 px from u_P = (30, 50)
    assert out.source == "yolo" and out.box.center == pytest.approx((40, 50))
    out = tr.update(FRAME)  # APCE 3 < 10
    assert out.box.center == pytest.approx((120, 60))
    assert det.shapes == [(120, 160), (96, 96), (96, 96), (120, 160)]
    assert tr.stats["yolo_calls"] == 3 and tr.stats["yolo_region_calls"] == 2
    assert tr.stats["yolo_frame_calls"] == 2


def test_a_box_cut_by_the_region_edge_is_not_trusted():
    cfg = PipelineConfig(appearance_min=-1.0, physics_px=12.0, physics_box_factor=0.0)
    big = np.zeros((300, 400, 3), np.uint8)
    det = ScriptedDetector([(box_at(200, 150), 0.9),
                            (BoundingBox(90.0, 40.0, 96.0, 50.0), 0.9),  # touches the region's right edge
                            (box_at(250, 150), 0.9)])
    kcf = ScriptedKcf([(box_at(260, 150), 30.0)])
    tr = YoloKcfTracker(det, cfg, kcf)
    tr.update(big)
    assert tr.update(big).box.center == pytest.approx((250, 150))
    assert det.shapes == [(300, 400), (96, 96), (300, 400)]


def test_region_covers_the_physics_threshold_and_the_frame_bounds_it():
    cfg = PipelineConfig()
    tr = YoloKcfTracker(ScriptedDetector([(box_at(390, 290, 30.0), 0.9)]), cfg, ScriptedKcf([]))
    tr.update(np.zeros((300, 400, 3), np.uint8))
    x0, y0, side = tr.redetect_region((300, 400), tr.prediction())
    # 3 x (1.5 x 42.4 px diagonal + 30 px) = 281 px, rounded up to 288; pushed inside the frame
    assert side == 288 and (x0, y0) == (400 - 288, 300 - 288)
    assert YoloKcfTracker(ScriptedDetector([]), PipelineConfig(redetect_side=0),
                          ScriptedKcf([])).redetect_region((300, 400), np.array([50.0, 50.0])) is None


def test_a_verification_searches_its_own_square_and_a_rejection_the_usual_one():
    """``verify_side`` sizes the square YOLO checks a passing KCF box in; a rejection still gets the
    region that covers the physics threshold (96 px here)."""
    big = np.zeros((300, 400, 3), np.uint8)
    cfg = PipelineConfig(appearance_min=-1.0, physics_px=12.0, physics_box_factor=0.0, apce_min=10.0,
                         apce_warmup=100, verify_every=2, verify_side=48)
    det = ScriptedDetector([(box_at(200, 150), 0.9),  # frame 0: the whole frame
                            (box_at(20, 20), 0.9),  # frame 2: the verification's square (region pixels)
                            (box_at(40, 40), 0.9)])  # frame 3: the rejection's region
    kcf = ScriptedKcf([(box_at(201, 150), 30.0), (box_at(202, 150), 30.0), (box_at(260, 150), 30.0)])
    tr = YoloKcfTracker(det, cfg, kcf)
    assert tr.update(big).source == "yolo"
    assert tr.update(big).source == "kcf"
    verified = tr.update(big)  # the second KCF frame passes and is handed to YOLO: x 178-226, y 126-174
    assert verified.source == "yolo" and verified.box.center == pytest.approx((198, 146))
    assert tr.update(big).source == "yolo"  # (260, 150) is 65 px from u_P: rejected
    assert det.shapes == [(300, 400), (48, 48), (96, 96)]
    assert tr.stats["verifications"] == 1 and tr.stats["rejected_physics"] == 1


@pytest.mark.parametrize("field,value", [("appearance_min", 1.5), ("appearance_pad", -1),
                                         ("redetect_side", -8), ("redetect_factor", 0.0),
                                         ("verify_side", -1)])
def test_pipeline_config_names_the_bad_value(field, value):
    with pytest.raises(ValueError, match=field):
        PipelineConfig(**{field: value})


def test_a_lost_target_is_searched_for_in_the_whole_frame_every_kth_frame_after_the_first_misses():
    # frame 0 finds the target; frame 1's KCF result fails the APCE check and YOLO misses it in the
    # region and the frame (miss 1); frames 2-4 search the whole frame (misses 2-4); from then on,
    # with lost_search_after 3 and lost_search_every 3, two frames in three search only the 96 px
    # region around the propagated prediction (frames 5, 6, 8, 9) and every third the frame (7); a find
    # in the region on frame 9 re-acquires the target. The flowchart (paper(), previous()) searches
    # the whole frame on every frame
    region, frame = (96, 96), FRAME.shape[:2]
    det = ScriptedDetector([(box_at(50, 50), 0.9)] + [None] * 9 + [(box_at(40, 60), 0.9)])
    cfg = PipelineConfig(lost_search_after=3, lost_search_every=3, appearance_min=-1.0, verify_every=0,
                         apce_min=10.0)
    tr = YoloKcfTracker(det, cfg, ScriptedKcf([(box_at(50, 50), 3.0)]))
    out = [tr.update(FRAME) for _ in range(10)]
    assert [o is not None for o in out] == [True] + [False] * 8 + [True]
    assert det.shapes == [frame, region, frame, frame, frame, frame, region, region, frame, region, region]
    assert tr.stats["region_only_searches"] == 4 and tr._misses == 0
    for cfg in (PipelineConfig.paper(), PipelineConfig.previous()):
        assert cfg.lost_search_every == 1
    with pytest.raises(ValueError, match="lost_search_every=0"):
        PipelineConfig(lost_search_every=0)
