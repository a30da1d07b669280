"""Ego-motion: the homography of a camera rotation, and a tracker that subtracts it."""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation
from test_pipeline import FRAME, ScriptedDetector, ScriptedKcf, box_at

from perception.box import Detection
from perception.camera_model import CameraIntrinsics
from perception.camera_motion import CameraMotion
from perception.detector import Detector
from perception.kcf import KcfResult
from perception.pipeline import PipelineConfig, YoloKcfTracker

K = CameraIntrinsics.from_fov(160, 120, 80.0)


def _project(r_wc, c, p):
    pc = r_wc.T @ (p - c)
    return np.array([K.fx * pc[0] / pc[2] + K.cx, K.fy * pc[1] / pc[2] + K.cy])


def _pose(yaw_deg, pitch_deg=0.0, roll_deg=0.0):
    """world<-optical for a camera looking along world x (optical z) with small extra turns."""
    base = np.array([[0.0, 0.0, 1.0], [-1.0, 0.0, 0.0], [0.0, -1.0, 0.0]])  # optical x,y,z in world
    turn = Rotation.from_euler("zyx", [yaw_deg, pitch_deg, roll_deg], degrees=True).as_matrix()
    return turn @ base


def test_a_rotation_moves_a_distant_point_as_the_homography_says():
    r0, r1 = _pose(0.0), _pose(4.0, -2.0, 3.0)
    far = np.array([1e7, 2e5, -1e5])  # effectively at infinity
    u0, u1 = _project(r0, np.zeros(3), far), _project(r1, np.zeros(3), far)
    assert np.linalg.norm(u1 - u0) > 5  # the turn moved it
    assert CameraMotion.between(r0, r1, K).warp(u0) == pytest.approx(u1, abs=1e-6)


def test_with_translation_and_depth_a_near_point_is_warped_exactly():
    r0, r1 = _pose(0.0), _pose(3.0, 1.0)
    c0, c1 = np.zeros(3), np.array([0.5, -0.3, 0.2])
    p = np.array([8.0, 1.0, -0.5])
    u0, u1 = _project(r0, c0, p), _project(r1, c1, p)
    motion = CameraMotion.between(r0, r1, K, c0, c1)
    depth = (r0.T @ (p - c0))[2]
    assert motion.warp(u0, depth) == pytest.approx(u1, abs=1e-9)
    assert np.linalg.norm(motion.warp(u0) - u1) > 0.5  # rotation alone is off for a point 8 m away


def test_several_points_warp_at_once_as_each_alone_and_one_turned_behind_stays():
    # the tracker warps its anchor, its velocity's end and KCF's centre in one call; each row must be
    # the single-point warp, and a point the turn takes behind the camera (a 100 deg yaw moves the
    # left edge's ray behind it) is left where it was, alone or among others
    r0, r1 = _pose(0.0), _pose(100.0)
    motion = CameraMotion.between(r0, r1, K)
    points = np.array([[80.0, 60.0], [10.0, 100.0], [150.0, 5.0], [0.0, 60.0]])
    many = motion.warp(points)
    assert many.shape == points.shape
    for row, point in zip(many, points, strict=True):
        assert row == pytest.approx(motion.warp(point), abs=1e-12)
    rays = np.column_stack(((points[:, 0] - K.cx) / K.fx, (points[:, 1] - K.cy) / K.fy, np.ones(len(points))))
    behind = [i for i, ray in enumerate(rays) if (motion.rotation @ ray)[2] <= 0]
    assert behind, "the test needs a point the turn takes behind the camera"
    assert many[behind] == pytest.approx(points[behind])


def test_a_matrix_that_is_not_a_rotation_is_refused():
    with pytest.raises(ValueError, match="3 x 3 rotation matrix"):
        CameraMotion(np.diag([1.0, 1.0, -1.0]), K)  # a reflection: orthonormal, left-handed
    with pytest.raises(ValueError, match="3 x 3 rotation matrix"):
        CameraMotion(np.eye(3) * (1 + 2e-6), K)  # a scaling just beyond the 1e-6 tolerance
    CameraMotion(np.eye(3) * (1 + 2e-7), K)  # within it
    with pytest.raises(ValueError, match="translation must be 3 finite metres"):
        CameraMotion(np.eye(3), K, np.array([0.0, np.nan, 0.0]))


class TruthDetector(Detector):
    """Finds the target exactly where it is in the current frame (``now`` is set by the loop)."""

    def __init__(self, truth):
        self.truth, self.now, self.calls = truth, 0, 0

    def detect(self, image):
        self.calls += 1
        return [Detection(box_at(*self.truth[self.now]), 0.9, "yolo")]


class TruthKcf(ScriptedKcf):
    """A filter that finds the target exactly, and records where it was asked to search."""

    def __init__(self, detector):
        super().__init__([])
        self.detector, self.centres = detector, []

    def detect(self, gray, center=None):
        self.detects += 1
        self.centres.append(center)
        return KcfResult(box_at(*self.detector.truth[self.detector.now]), np.zeros((4, 4)), 1.0, 50.0)


def _shaky_run(use_motion: bool):
    """A target fixed in the world, filmed by a camera that yaws +-3 deg every frame (a shaky
    operator); detector and filter find it exactly where it is in each frame."""
    yaws = [0.0] + [3.0 * (-1) ** i for i in range(12)]
    poses = [_pose(y) for y in yaws]
    target = np.array([1e6, 0.0, 0.0])
    det = TruthDetector([_project(r, np.zeros(3), target) for r in poses])
    kcf = TruthKcf(det)
    cfg = PipelineConfig.paper(physics_px=8.0, physics_box_factor=0.0, apce_min=1.0)
    tracker = YoloKcfTracker(det, cfg, kcf=kcf)
    for i, r in enumerate(poses):
        det.now = i
        tracker.update(FRAME, CameraMotion.between(poses[i - 1], r, K) if use_motion and i else None)
    return tracker, det, kcf


def test_the_tracker_subtracts_the_camera_turn_from_its_physics_check():
    shaken, det_plain, _ = _shaky_run(use_motion=False)
    steady, det_ego, kcf = _shaky_run(use_motion=True)
    # 3 deg of yaw moves the target about 6 px: without the motion the two-point velocity takes the
    # shake for the target's motion and the prediction misses by twice that, past the 8 px threshold
    assert shaken.stats["rejected_physics"] >= 5 and det_plain.calls >= 6
    assert steady.stats["rejected_physics"] == 0 and det_ego.calls == 1 and steady.stats["kcf_accepts"] == 12
    assert steady.stats["ego_motion_frames"] == 12
    assert np.linalg.norm(steady._velocity) < 1e-6  # the target did not move: nor does its estimate
    # KCF searched where the target now is, the last box carried through the camera's turn
    for centre, now in zip(kcf.centres, range(1, 13), strict=True):
        assert centre == pytest.approx(tuple(det_ego.truth[now]), abs=1e-6)


def test_without_a_motion_the_tracker_is_the_flowchart_exactly():
    a, _, _ = _shaky_run(use_motion=False)
    det = ScriptedDetector([(box_at(80, 60), 0.9)] + [None] * 20)
    assert "ego_motion_frames" not in a.stats
    b = YoloKcfTracker(det, PipelineConfig.paper(), kcf=ScriptedKcf([(box_at(81, 60), 50.0)]))
    b.update(FRAME)
    b.update(FRAME, None)
    assert b.stats["kcf_accepts"] == 1 and "ego_motion_frames" not in b.stats


def test_verification_hands_every_nth_kcf_frame_to_yolo():
    truth = [(80.0 + i, 60.0) for i in range(12)]
    det = TruthDetector(truth)
    kcf = TruthKcf(det)
    tracker = YoloKcfTracker(det, PipelineConfig.paper(apce_min=1.0, verify_every=3), kcf=kcf)
    for i in range(len(truth)):
        det.now = i
        tracker.update(FRAME)
    # frame 0 is YOLO's; then two KCF frames are accepted and the third is verified by YOLO, which
    # retrains the filter and starts the count again: YOLO on frames 0, 3, 6, 9
    assert det.calls == 4 and tracker.stats["verifications"] == 3 and tracker.stats["kcf_accepts"] == 8
    with pytest.raises(ValueError, match="verify_every=-1 is invalid"):
        PipelineConfig(verify_every=-1)
