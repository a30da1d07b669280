"""Controllers a user might write, loaded by the harness tests as ``sample_controllers:Class``."""

import sys
import time

from controllers.base import Controller, VelocityCommand
from controllers.mpc import SolverFailureError
from sim.bullet import pybullet


class Hover(Controller):
    name = "hover"

    def act(self, measurement):
        return VelocityCommand()


class SlowHover(Hover):
    """Hovers at 20 ms an act(): a study of it lasts long enough to be interrupted on any machine."""

    name = "slow_hover"

    def act(self, measurement):
        time.sleep(0.02)
        return VelocityCommand()


class _Faulty(Controller):
    """Hovers, and does its fault at step ``at`` (1-based)."""

    at = 0

    def reset(self, context):
        super().reset(context)
        self.n = 0

    def act(self, measurement):
        self.n += 1
        return self.fault() if self.n == self.at else VelocityCommand()

    def fault(self) -> VelocityCommand:
        raise NotImplementedError


class RaisesAtStep5(_Faulty):
    name, at = "raiser", 5

    def fault(self):
        raise RuntimeError("sensor fusion diverged")


class NanAtStep3(_Faulty):
    name, at = "nan", 3

    def fault(self):
        return VelocityCommand(vx=float("nan"))


class HangsAtStep3(_Faulty):
    name, at = "hang", 3

    def fault(self):
        time.sleep(60)  # far past any step budget: the harness must interrupt it
        return VelocityCommand()


class SolverFailsAtStep4(_Faulty):
    name, at = "solver_fails", 4

    def fault(self):
        raise SolverFailureError("fatrop: restoration failed")


class LosesPhysicsAtStep5(_Faulty):
    """Stands in for a crashed physics server: drops every PyBullet client of its process."""

    name, at = "lose_physics", 5

    def fault(self):
        for cid in range(64):
            if pybullet.isConnected(physicsClientId=cid):
                pybullet.disconnect(physicsClientId=cid)
        return VelocityCommand()


class ExitsAtStep3(_Faulty):
    """Plugin code that calls ``sys.exit(0)``: it must fail its episode, not end the study."""

    name, at = "exits", 3

    def fault(self):
        sys.exit(0)


class InterruptsAtStep3(_Faulty):
    """Plugin code that raises ``KeyboardInterrupt`` itself: not a user's Ctrl-C."""

    name, at = "interrupts", 3

    def fault(self):
        raise KeyboardInterrupt
