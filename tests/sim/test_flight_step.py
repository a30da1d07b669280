"""The compiled control step (sim.flight_step) against the reference: PyBullet ticks with Quadrotor.substep.

The env flies a control step through the compiled Function only when both drones stay clear of
everything, so there it must be what PyBullet would have done; near the ground, the scenery or
each other the env steps PyBullet, so crashes and their timing are unchanged.
"""

import dataclasses
import math

import numpy as np
import pytest

from controllers.base import VelocityCommand
from sim import ActiveTrackingEnv, EnvConfig
from sim.bullet import pybullet as p
from sim.flight_step import ControlStep, loop_flags
from sim.maneuvers import SineManeuver
from sim.quadrotor import Quadrotor, QuadrotorModel

# The compiled graph repeats Bullet's floating-point operations in order; what differs is the
# rounding of hypot (CasADi uses the C library's, Python its own): ulps, not a model change.
TOL = 1e-9


def _world():
    cid = p.connect(p.DIRECT)
    p.setGravity(0, 0, -9.81, physicsClientId=cid)
    p.setTimeStep(1 / 240, physicsClientId=cid)
    return cid


def _observed(quad):
    """The flight state with the orientation as PyBullet reads it back (the compiled step stores
    the quaternion Bullet would have stored, which reads back possibly negated: the same rotation)."""
    x = quad.flight_state()
    x[3:7] = p.getBasePositionAndOrientation(quad.body, physicsClientId=quad.client)[1]
    return x


def _reference_step(cid, chaser, target, cmd, velocities):
    chaser.set_command(cmd)
    for i in range(24):
        if i % chaser.velocity_loop_every == 0:
            vx, vy, vz = velocities[i // chaser.velocity_loop_every]
            yaw = target.yaw()
            c, s = math.cos(yaw), math.sin(yaw)
            target.set_command(VelocityCommand(c * vx + s * vy, -s * vx + c * vy, vz, 0.0))
        chaser.substep()
        target.substep()
        p.stepSimulation(physicsClientId=cid)


def test_compiled_steps_mixed_with_pybullet_ticks_follow_the_reference():
    """Two worlds fly the same random commands, gusts and target set-points for 12 s: one always
    in PyBullet ticks, the other in compiled steps, every third step in PyBullet ticks (so the
    hand-over both ways, with Bullet's stale world inertia after a pose reset, is exercised), at
    every velocity-loop phase, and turning past 120 degrees of yaw, where Bullet's quaternion
    read-back takes its other branches."""
    model = QuadrotorModel.load()
    worlds = []
    for _ in range(2):
        cid = _world()
        worlds.append((cid, Quadrotor(cid, model, (0, 0, 50)), Quadrotor(cid, model, (8, 0, 50))))
    compiled = ControlStep(model, 240.0, 24)
    rng = np.random.default_rng(3)
    phases, yaws = set(), []
    for k in range(120):
        cmd = VelocityCommand(*(rng.uniform(-1, 1, 4) * [4.0, 4.0, 1.5, 0.4] + [0, 0, 0, 1.2]))
        velocities = rng.uniform(-3, 3, (5, 3))
        wind = tuple(rng.uniform(-2, 2, 3))
        for _, ch, tg in worlds:
            ch.wind = tg.wind = wind
        _reference_step(worlds[0][0], worlds[0][1], worlds[0][2], cmd, velocities)
        cid, ch, tg = worlds[1]
        if k == 0 or k % 3 == 2:
            _reference_step(cid, ch, tg, cmd, velocities)
        else:
            assert ch.ticked and tg.ticked
            phases.add(ch.loop_phase)
            xc, xt, _, _ = compiled(ch.flight_state(), tg.flight_state(), cmd.as_array(), velocities.ravel(), wind,
                                    loop_flags(ch.loop_phase, 24, ch.velocity_loop_every))
            ch.set_flight_state(xc, 24)
            tg.set_flight_state(xt, 24)
        for a, b in ((worlds[0][1], ch), (worlds[0][2], tg)):
            ref, got = _observed(a), _observed(b)
            assert np.allclose(got, ref, rtol=TOL, atol=TOL), (k, np.abs(got - ref).max())
        yaws.append(ch.yaw())
    for cid, _, _ in worlds:
        p.disconnect(cid)
    assert phases == set(range(5))
    assert max(abs(y) for y in yaws) > math.radians(150)


def _fly(compiled: bool, steps: int, action=None, amplitude=1.5, **scenario):
    config = EnvConfig()
    config = dataclasses.replace(config, scenario=dataclasses.replace(config.scenario, **scenario))
    env = ActiveTrackingEnv(config)
    used = []
    fly = env._fly_compiled

    def spy(cmd, wind, maneuver):
        used.append(compiled and fly(cmd, wind, maneuver))
        return used[-1]

    env._fly_compiled = spy
    env.reset(seed=5, options={"maneuver": SineManeuver(amplitude, 0.2, "xy")})
    rows, info = [], {}
    for _ in range(steps):
        a = np.array([0.6, 0.2, 0.1, 0.3] if action is None else action, dtype=np.float32)
        _, reward, term, trunc, info = env.step(a)
        t = info["truth"]
        rows.append(np.r_[t.chaser_position, t.target_position, t.target_velocity, reward])
        if term or trunc:
            break
    env.close()
    return np.array(rows), info["termination"], used


def test_an_episode_flies_compiled_steps_with_the_reference_trajectory():
    ref, ref_end, _ = _fly(False, 60)
    got, got_end, used = _fly(True, 60)
    assert got_end == ref_end
    assert used[0] is False and all(used[1:])  # the first step is PyBullet's (fresh bodies), then compiled
    assert np.allclose(got, ref, rtol=TOL, atol=TOL), np.abs(got - ref).max()


@pytest.mark.parametrize("action,scenario", [
    ([0, 0, -1, 0], {"altitude": 15.0}),  # down through the trees into the ground
    ([1, 0, 0, 0], {"target_ahead": 4.0}),  # into the target
])
def test_crashes_happen_at_the_same_step_as_in_pybullet_ticks(action, scenario):
    """Compiled steps while clear, PyBullet's ticks from the approach on: the same crash, same step."""
    ref, ref_end, _ = _fly(False, 100, action, amplitude=0.0, lost_steps=500, **scenario)
    got, got_end, used = _fly(True, 100, action, amplitude=0.0, lost_steps=500, **scenario)
    assert ref_end == got_end == "crash"
    assert len(got) == len(ref)
    assert any(used) and not used[-1]  # compiled steps flew before; the contact step was PyBullet's
    assert np.allclose(got, ref, rtol=TOL, atol=TOL), np.abs(got - ref).max()


def test_contacts_are_none_after_bodies_moved_clear():
    from sim.world import World

    world = World()
    world.reset(EnvConfig().scenery, np.random.default_rng(0))
    quad = Quadrotor(world.client, QuadrotorModel.load(), (0, 0, 0.05))
    for _ in range(3):
        quad.substep()
        world.step()
    assert world.contacts(quad.body)  # resting on the ground
    x = quad.flight_state()
    x[2] = 30.0
    quad.set_flight_state(x, 0)
    world.bodies_moved()
    assert world.contacts(quad.body) == []
    world.close()
