"""Target behaviours: what the target drone is commanded to fly, one class per file.

A behaviour (``sim.targets.base.Target``) is asked, every control step, for the target's world
velocity given the time, its own state and the chaser's; the env hands that velocity to the target's
autopilot, so every target flies through the same rotor model and limits. A scenario distribution
(``sim.scenarios``) draws one behaviour per episode from the episode's generator.
"""
