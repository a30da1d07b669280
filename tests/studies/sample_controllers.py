"""Controllers a user might write, loaded by the harness tests as ``sample_controllers:Class``."""

from controllers.base import Controller, VelocityCommand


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
