"""The base of the fault-probe plug-ins that two test files write into a folder for their workers: a
controller that hovers and, on seed 1's second step, does its subclass's fault. Source text, since the
plug-in module is written to disk (spawned workers import it from there); it needs ``Controller`` and
``VelocityCommand`` imported above it."""

ON_SEED_1 = '''

class _OnSeed1(Controller):
    """Hovers; on the episode of seed 1, at its second step, does its fault."""

    def reset(self, context):
        super().reset(context)
        self.seed, self.n = context.seed, 0

    def act(self, measurement):
        self.n += 1
        if self.seed == 1 and self.n == 2:
            self.fault()
        return VelocityCommand()
'''
