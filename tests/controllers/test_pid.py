"""The IBVS-PID's sign conventions, anti-windup and lost-target behaviour."""

import math

import pytest

from controllers.base import ControllerContext, Limits, Measurement
from controllers.pid import IbvsPid, PidConfig
from controllers.pid_terms import PidTerm
from perception.box import BoundingBox
from perception.camera_model import CameraIntrinsics

K = CameraIntrinsics.from_fov(400, 300, 80.0)
LIMITS = Limits()


def _m(u: float | None, v: float = 150.0, rng: float | None = 8.0, t: float = 0.0) -> Measurement:
    box = None if u is None else BoundingBox(u - 8, v - 4, u + 8, v + 4)
    return Measurement(t, box, 0.9 if box else 0.0, "test", rng if box else None, (0.0, 0.0, 0.0), 0.0, K)


def _pid(**kw) -> IbvsPid:
    ctl = IbvsPid(PidConfig(**kw))
    ctl.reset(ControllerContext(0.1, K, 8.0, LIMITS))
    return ctl


def test_centred_target_at_desired_range_gives_zero_command():
    cmd = _pid().act(_m(200.0))
    assert cmd.as_array() == pytest.approx([0, 0, 0, 0], abs=1e-12)


def test_each_error_drives_the_axis_that_corrects_it():
    right = _pid(ki_psi=0, kd_psi=0, ki_y=0, kd_y=0).act(_m(220.0))
    assert right.yaw_rate < 0 and right.vy < 0  # target right of centre: turn right, move right
    e_u = 20.0 / K.fx
    assert right.yaw_rate == pytest.approx(-PidConfig().k_psi * e_u)
    assert right.vy == pytest.approx(-PidConfig().k_y * e_u * 8.0)
    below = _pid().act(_m(200.0, v=200.0))
    assert below.vz < 0 and below.yaw_rate == 0  # below centre: descend
    far = _pid(ki_x=0, kd_x=0).act(_m(200.0, rng=10.0))
    assert far.vx == pytest.approx(PidConfig().k_x * 2.0)  # 2 m too far: forward


def test_range_falls_back_to_box_width_without_a_range_measurement():
    ctl = _pid(ki_x=0, kd_x=0)
    width_px = 16.0
    d = PidConfig().target_width * K.fx / width_px
    assert ctl.act(_m(200.0, rng=None)).vx == pytest.approx(PidConfig().k_x * (d - 8.0))


def test_commands_saturate_at_limits_and_integrator_does_not_wind_up():
    term = PidTerm(kp=1.0, ki=1.0, kd=0.0, limit=1.0)
    for _ in range(200):
        assert term.update(10.0, 0.1) == 1.0
    # saturated the whole time: the integral did not grow, so the output follows the error at once
    assert term.integral == pytest.approx(0.0)
    assert term.update(-0.5, 0.1) == pytest.approx(-0.5 + 1.0 * -0.05)


def test_lost_target_holds_then_searches_toward_last_seen_side():
    ctl = _pid(hold_steps=3)
    seen = ctl.act(_m(300.0, v=100.0))  # right and above
    held = [ctl.act(_m(None)) for _ in range(3)]
    assert all(h == seen for h in held)
    search = ctl.act(_m(None))
    assert (search.vx, search.vy) == (0.0, 0.0)
    assert search.yaw_rate == pytest.approx(-0.5 * LIMITS.yaw_rate)
    assert search.vz == pytest.approx(0.5 * LIMITS.vz)
    assert all(math.isfinite(x) for x in search.as_array())
