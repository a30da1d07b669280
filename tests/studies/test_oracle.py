"""The privileged reference: the MPC's plan on the truth, the target's future from its commands."""

import math

import numpy as np
import pytest

from controllers.base import ControllerContext, Limits, Measurement
from controllers.mpc_model import Model, Weights
from controllers.mpc_rti import RtiProblem
from controllers.registry import BENCHMARK, REFERENCE, make
from perception.camera_model import CameraIntrinsics
from sim.privileged import PrivilegedState
from studies.reference.oracle import Oracle, OracleConfig

K = CameraIntrinsics.from_fov(400, 300, 80.0)
CTX = ControllerContext(0.1, K, 8.0, Limits(vx=2.0, vy=1.5, vz=1.0, yaw_rate_deg=40.0))
CAMERA = np.array([0.0, 0.0, 50.0])
TARGET = np.array([12.0, 3.0, 51.0])


def _measurement(yaw: float = 0.1) -> Measurement:
    return Measurement(0.0, None, 0.0, "test", None, (0.5, 0.0, 0.0), yaw, K)


def _oracle() -> Oracle:
    ctl = make(REFERENCE)
    assert isinstance(ctl, Oracle)
    ctl.reset(CTX)
    return ctl


def test_the_reference_is_not_a_benchmark_controller():
    assert REFERENCE not in BENCHMARK


def test_acting_without_the_truth_is_refused():
    with pytest.raises(RuntimeError, match="observe"):
        _oracle().act(_measurement())


def test_held_velocity_plans_what_the_rti_plans_with_one_velocity():
    """A reactive target (no known commands): its velocity is held over the horizon, so the stage-wise
    problem is the MPC's own one-velocity problem, to the bit."""
    c = OracleConfig().mpc
    model = Model.of(c.horizon, c.step, c.tau_velocity,
                     Weights(c.w_range, c.w_bearing, c.w_elevation, c.w_effort, c.w_rate, c.w_slack, c.fov_margin), CTX)
    ctl, v = _oracle(), np.array([1.0, -0.5, 0.2])
    ctl.observe(PrivilegedState(CAMERA, TARGET, v, None))
    cmd = ctl.act(_measurement(0.1)).as_array()
    x0 = np.concatenate((TARGET - CAMERA, [0.5 * math.cos(0.1), 0.5 * math.sin(0.1), 0.0], [0.1], np.zeros(4)))
    plan = RtiProblem(model, c.cold_iterations).solve(x0, v)
    np.testing.assert_array_equal(cmd, plan[0])


def test_the_target_velocity_follows_its_commands_through_the_autopilot_lag():
    c = OracleConfig().mpc
    a = math.exp(-c.step / c.tau_velocity)
    commands = np.tile([4.0, 0.0, 0.0], (c.horizon, 1))
    v = _oracle().target_velocities(PrivilegedState(CAMERA, TARGET, np.zeros(3), commands))
    assert v.shape == (3, c.horizon)
    np.testing.assert_allclose(v[0], 4.0 * (1 - a ** np.arange(c.horizon)))  # the first-order step response
    assert np.all(v[1:] == 0.0)


def test_knowing_the_target_will_turn_changes_the_plan():
    """A target 9 m ahead flying away at 2 m/s, about to reverse: the oracle, told so, closes slower
    than the same oracle holding the current velocity (which chases at the 2 m/s limit)."""
    ahead = CAMERA + np.array([9.0, 0.0, 0.0])
    ctl, v = _oracle(), np.array([2.0, 0.0, 0.0])
    ctl.observe(PrivilegedState(CAMERA, ahead, v, np.tile([-2.0, 0.0, 0.0], (ctl.lookahead, 1))))
    told = ctl.act(_measurement(0.0)).vx
    held = _oracle()
    held.observe(PrivilegedState(CAMERA, ahead, v, None))
    assert told < held.act(_measurement(0.0)).vx - 0.1
