"""PyBullet world, quadrotors, FPV camera, maneuvers and the gymnasium tracking environment.

Importing ``sim`` registers the environment with gymnasium (``gym.make(sim.ENV_ID)``) and loads
nothing heavy: the environment and its configs (PyBullet, the perception front-ends) load on first
use of ``sim.ActiveTrackingEnv`` and the other names below, so a light submodule such as
``sim.maneuvers`` costs only itself.
"""

from importlib import import_module
from typing import TYPE_CHECKING

import gymnasium as gym

ENV_ID = "chasebench/ActiveTracking-v0"

if ENV_ID not in gym.registry:
    gym.register(ENV_ID, entry_point="sim.env:ActiveTrackingEnv")

_LAZY = {
    "ActiveTrackingEnv": "sim.env",
    "Truth": "sim.env",
    "DiscreteActions": "sim.discrete",
    "EnvConfig": "sim.config",
    "ScenarioConfig": "sim.config",
}

if TYPE_CHECKING:
    from sim.config import EnvConfig, ScenarioConfig
    from sim.discrete import DiscreteActions
    from sim.env import ActiveTrackingEnv, Truth

__all__ = ["ENV_ID", "ActiveTrackingEnv", "DiscreteActions", "EnvConfig", "ScenarioConfig", "Truth"]


def __getattr__(name: str) -> object:
    if name in _LAZY:
        return getattr(import_module(_LAZY[name]), name)
    raise AttributeError(f"module 'sim' has no attribute {name!r}")
