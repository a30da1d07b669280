"""PyBullet world, quadrotors, FPV camera, maneuvers and the gymnasium tracking environment."""

import gymnasium as gym

from sim.config import EnvConfig, ScenarioConfig
from sim.discrete import DiscreteActions
from sim.env import ActiveTrackingEnv, Truth

ENV_ID = "chasebench/ActiveTracking-v0"

if ENV_ID not in gym.registry:
    gym.register(ENV_ID, entry_point="sim.env:ActiveTrackingEnv")

__all__ = ["ENV_ID", "ActiveTrackingEnv", "DiscreteActions", "EnvConfig", "ScenarioConfig", "Truth"]
