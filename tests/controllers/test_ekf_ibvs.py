"""EKF-IBVS: directions of its commands, feed-forward, and behaviour through a dropout."""

import math

import pytest

from controllers.base import ControllerContext, Limits, Measurement
from controllers.ekf_ibvs import EkfIbvs, EkfIbvsConfig
from perception.box import BoundingBox
from perception.camera_model import CameraIntrinsics

K = CameraIntrinsics.from_fov(400, 300, 80.0)


def _m(u, v=150.0, rng=8.0, t=0.0):
    box = None if u is None else BoundingBox(u - 8, v - 4, u + 8, v + 4)
    return Measurement(t, box, 0.9 if box else 0.0, "test", rng if box else None, (0.0, 0.0, 0.0), 0.0, K)


def _ctl(**kw):
    ctl = EkfIbvs(EkfIbvsConfig(**kw))
    ctl.reset(ControllerContext(0.1, K, 8.0, Limits()))
    return ctl


def test_centred_target_at_desired_range_gives_near_zero_command():
    ctl = _ctl()
    cmd = [ctl.act(_m(200.0, t=0.1 * k)) for k in range(20)][-1]
    assert cmd.as_array() == pytest.approx([0, 0, 0, 0], abs=0.05)


def test_offsets_drive_the_correcting_axes():
    right = _ctl(feedforward=0.0).act(_m(260.0))
    assert right.yaw_rate < 0 and right.vy < 0  # right of centre: turn right, move right
    above = _ctl(feedforward=0.0).act(_m(200.0, v=100.0))
    assert above.vz > 0
    far = _ctl(feedforward=0.0).act(_m(200.0, rng=10.0))
    assert far.vx == pytest.approx(0.8 * 2.0, rel=0.05)


def test_a_target_moving_left_is_fed_forward_and_predicted_through_a_dropout():
    ctl = _ctl()
    # the box drifts left 4 px per frame at 8 m: 4 / fx * 8 / 0.1 = 1.3 m/s to the left
    for k in range(30):
        cmd = ctl.act(_m(200.0 - 4.0 * k, t=0.1 * k))
    assert cmd.vy > 0.8 and cmd.yaw_rate > 0
    held = [ctl.act(_m(None, t=3.0 + 0.1 * k)) for k in range(10)]
    assert all(h.vy > 0.8 for h in held)  # predicted through the dropout, not frozen or stopped
    assert ctl.estimator.stats["predict_only"] == 10


def test_never_seen_target_means_a_search_turn_only():
    cmd = _ctl().act(_m(None))
    assert (cmd.vx, cmd.vy, cmd.vz) == (0.0, 0.0, 0.0)
    assert math.isfinite(cmd.yaw_rate)
