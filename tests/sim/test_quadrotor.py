"""Autopilot step responses against the figures documented in sim/quadrotor.py."""

import math

import numpy as np
import pytest

from controllers.base import VelocityCommand
from sim.step_response import step_response


def _step_response(cmd: VelocityCommand, axis: int, body_rate: bool = False, seconds: float = 4.0):
    name = "yaw_rate" if body_rate else ("vx", "vy", "vz")[axis]
    r = step_response(name, getattr(cmd, name), seconds)
    return r.y, r.climb


def _t90_overshoot(y: np.ndarray, target: float) -> tuple[float, float]:
    t90 = (np.argmax(y >= 0.9 * target) + 1) / 240
    return t90, (y.max() / target - 1) * 100


def test_hover_holds_altitude():
    _, dz = _step_response(VelocityCommand(), 2, seconds=2.0)
    assert abs(dz) < 0.02


def test_forward_velocity_step_matches_documented_response():
    y, dz = _step_response(VelocityCommand(vx=2.0), 0)
    t90, overshoot = _t90_overshoot(y, 2.0)
    # documented: 0.73 s to 90 %, 6 % overshoot; tolerance covers re-tuning noise of +-0.1 s / 3 %
    assert t90 == pytest.approx(0.73, abs=0.1)
    assert overshoot == pytest.approx(6.0, abs=3.0)
    assert y[-1] == pytest.approx(2.0, abs=0.1)
    assert abs(dz) < 0.1  # the thrust projection keeps altitude while pitching


def test_climb_step_reaches_setpoint():
    y, _ = _step_response(VelocityCommand(vz=2.0), 2)
    t90, overshoot = _t90_overshoot(y, 2.0)
    assert t90 == pytest.approx(0.6, abs=0.1)
    assert overshoot < 8.0


def test_yaw_rate_step_matches_documented_response():
    target = math.radians(60.0)
    y, _ = _step_response(VelocityCommand(yaw_rate=target), 0, body_rate=True, seconds=2.0)
    t90, overshoot = _t90_overshoot(y, target)
    assert t90 == pytest.approx(0.11, abs=0.03)
    assert overshoot < 20.0
    assert y[-1] == pytest.approx(target, rel=0.02)
