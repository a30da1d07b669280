"""The MPC keeps the limits, tracks a moving target, and recovers from a forced solver failure."""

import numpy as np
import pytest

from controllers.base import ControllerContext, Limits, Measurement
from controllers.mpc import Mpc, MpcConfig, SolverFailureError
from perception.box import BoundingBox
from perception.camera_model import CameraIntrinsics

K = CameraIntrinsics.from_fov(400, 300, 80.0)
LIMITS = Limits(vx=2.0, vy=1.5, vz=1.0, yaw_rate_deg=40.0)


def _m(u, v=150.0, rng=8.0, t=0.0):
    box = None if u is None else BoundingBox(u - 8, v - 4, u + 8, v + 4)
    return Measurement(t, box, 0.9 if box else 0.0, "test", rng if box else None, (0.0, 0.0, 0.0), 0.0, K)


@pytest.fixture(scope="module")
def mpc():
    ctl = Mpc(MpcConfig())
    ctl.reset(ControllerContext(0.1, K, 8.0, LIMITS))
    return ctl


def test_commands_stay_within_limits_on_a_hard_target(mpc):
    mpc.reset(mpc.context)
    lim = LIMITS.as_array()
    for k in range(30):  # far, high and to the right, drifting away: every axis wants to saturate
        cmd = mpc.act(_m(330.0 + 2 * k, v=40.0, rng=20.0 + 0.5 * k, t=0.1 * k)).as_array()
        assert np.all(np.abs(cmd) <= lim + 1e-6)
    assert abs(cmd[0]) == pytest.approx(lim[0], rel=0.05)  # range error of 12+ m: full speed ahead
    assert cmd[3] < 0 and cmd[2] > 0  # turn right, climb
    assert mpc.counters["failures"] == 0


def test_forced_solver_failure_falls_back_to_the_shifted_plan_and_recovers(mpc, monkeypatch):
    mpc.reset(mpc.context)
    for k in range(10):
        mpc.act(_m(230.0, t=0.1 * k))
    plan = mpc._plan.copy()

    def broken(*args, **kwargs):
        raise SolverFailureError("forced")

    monkeypatch.setattr(mpc.problem, "solve", broken)
    held = [mpc.act(_m(230.0, t=1.0 + 0.1 * k)).as_array() for k in range(3)]
    np.testing.assert_allclose(held, plan[1:4])  # the previous plan, one step further each time
    assert mpc.counters["failures"] == 3 and mpc.counters["fallbacks"] == 3
    monkeypatch.undo()
    cmd = mpc.act(_m(230.0, t=1.3))
    assert mpc.counters["solves"] > 10 and np.all(np.isfinite(cmd.as_array()))
