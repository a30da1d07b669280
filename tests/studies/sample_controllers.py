"""Controllers a user might write, loaded by the harness tests as ``sample_controllers:Class``."""

import time

from controllers.base import Controller, VelocityCommand
from controllers.mpc import SolverFailureError
from sim.bullet import pybullet


class Hover(Controller):
    name = "hover"

    def act(self, measurement):
        return VelocityCommand()


class RaisesAtStep5(Controller):
    name = "raiser"

    def reset(self, context):
        super().reset(context)
        self.n = 0

    def act(self, measurement):
        self.n += 1
        if self.n == 5:
            raise RuntimeError("sensor fusion diverged")
        return VelocityCommand()


class NanAtStep3(Controller):
    name = "nan"

    def reset(self, context):
        super().reset(context)
        self.n = 0

    def act(self, measurement):
        self.n += 1
        return VelocityCommand(vx=float("nan")) if self.n == 3 else VelocityCommand()


class HangsAtStep3(Controller):
    name = "hang"

    def reset(self, context):
        super().reset(context)
        self.n = 0

    def act(self, measurement):
        self.n += 1
        if self.n == 3:
            time.sleep(60)  # far past any step budget: the harness must interrupt it
        return VelocityCommand()


class SolverFailsAtStep4(Controller):
    name = "solver_fails"

    def reset(self, context):
        super().reset(context)
        self.n = 0

    def act(self, measurement):
        self.n += 1
        if self.n == 4:
            raise SolverFailureError("fatrop: restoration failed")
        return VelocityCommand()


class LosesPhysicsAtStep5(Controller):
    """Stands in for a crashed physics server: drops every PyBullet client of its process."""

    name = "lose_physics"

    def reset(self, context):
        super().reset(context)
        self.n = 0

    def act(self, measurement):
        self.n += 1
        if self.n == 5:
            for cid in range(64):
                if pybullet.isConnected(physicsClientId=cid):
                    pybullet.disconnect(physicsClientId=cid)
        return VelocityCommand()
