"""The paper's 13 discrete actions (``controllers.actions``) on the continuous action space."""

from __future__ import annotations

import gymnasium as gym
import numpy as np

from controllers.actions import ACTION_TABLE, PAPER_YAW_FRACTION, action_units


class DiscreteActions(gym.ActionWrapper):
    def __init__(self, env: gym.Env, linear_fraction: float = 1.0,
                 yaw_fraction: float = PAPER_YAW_FRACTION) -> None:
        super().__init__(env)
        self.linear_fraction, self.yaw_fraction = linear_fraction, yaw_fraction
        self.commands = action_units(linear_fraction, yaw_fraction).astype(np.float32)
        self.action_space = gym.spaces.Discrete(len(ACTION_TABLE))

    def action(self, action) -> np.ndarray:
        idx = int(action)
        if not 0 <= idx < len(ACTION_TABLE):
            raise ValueError(f"action {action!r} is invalid: allowed 0..{len(ACTION_TABLE) - 1}")
        return self.commands[idx]
