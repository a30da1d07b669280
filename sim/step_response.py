"""Autopilot step responses of one quadrotor in its own PyBullet client (identification and tests)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from controllers.base import VelocityCommand
from sim.bullet import pybullet as p
from sim.quadrotor import Quadrotor, QuadrotorModel

AXES = ("vx", "vy", "vz", "yaw_rate")


@dataclass(frozen=True)
class StepResponse:
    t: np.ndarray  # s since the step, one sample per physics tick
    y: np.ndarray  # the commanded axis: level-frame velocity (m/s) or body yaw rate (rad/s)
    step: float
    climb: float  # altitude change over the step (m): the thrust projection should keep it near zero


def step_response(axis: str, step: float, seconds: float = 4.0, airframe: str = "x450",
                  physics_hz: float = 240.0) -> StepResponse:
    """Hover for a second, then command ``step`` on ``axis`` (one of ``AXES``) and record it."""
    if axis not in AXES:
        raise ValueError(f"axis={axis!r} is invalid: allowed {', '.join(AXES)}")
    cid = p.connect(p.DIRECT)
    try:
        p.setGravity(0, 0, -9.81, physicsClientId=cid)
        p.setTimeStep(1 / physics_hz, physicsClientId=cid)
        quad = Quadrotor(cid, QuadrotorModel.load(airframe), (0, 0, 50), physics_hz=physics_hz)
        for _ in range(int(physics_hz)):
            quad.substep()
            p.stepSimulation(physicsClientId=cid)
        start_z = quad.state()[0][2]
        quad.set_command(VelocityCommand(**{axis: step}))
        out = []
        for _ in range(int(seconds * physics_hz)):
            quad.substep()
            p.stepSimulation(physicsClientId=cid)
            pos, rot, vel, ang = quad.state()
            if axis == "yaw_rate":
                out.append((rot.T @ ang)[2])
            else:
                yaw = np.arctan2(rot[1, 0], rot[0, 0])
                c, s = np.cos(yaw), np.sin(yaw)
                level = (c * vel[0] + s * vel[1], -s * vel[0] + c * vel[1], vel[2])
                out.append(level[AXES.index(axis)])
        t = np.arange(1, len(out) + 1) / physics_hz
        return StepResponse(t, np.asarray(out), step, float(pos[2] - start_z))
    finally:
        p.disconnect(cid)
