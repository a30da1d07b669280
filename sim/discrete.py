"""The paper's 13 discrete actions on the continuous velocity-command action space.

Linear units are one full axis limit (``linear_fraction`` of it), turns are 30 deg/s as in the
paper, which is half the default 60 deg/s yaw-rate limit (``yaw_fraction`` = 0.5): the same
scale as the limits every controller shares. "Top Right" is up and to the right: +vz, -vy in
the FLU level frame.
"""

from __future__ import annotations

import gymnasium as gym
import numpy as np

# (vx, vy, vz, yaw) in units of the axis limits; yaw in units of yaw_fraction * limit
ACTION_TABLE: tuple[tuple[str, tuple[int, int, int, int]], ...] = (
    ("forward", (1, 0, 0, 0)),
    ("backward", (-1, 0, 0, 0)),
    ("turn_left", (0, 0, 0, 1)),
    ("turn_right", (0, 0, 0, -1)),
    ("forward_left", (1, 0, 0, 1)),
    ("forward_right", (1, 0, 0, -1)),
    ("backward_left", (-1, 0, 0, 1)),
    ("backward_right", (-1, 0, 0, -1)),
    ("top_right", (0, -1, 1, 0)),
    ("top_left", (0, 1, 1, 0)),
    ("bottom_right", (0, -1, -1, 0)),
    ("bottom_left", (0, 1, -1, 0)),
    ("hover", (0, 0, 0, 0)),
)


def action_units(linear_fraction: float = 1.0, yaw_fraction: float = 0.5) -> np.ndarray:
    """(13, 4) commands of the table in units of the limits (the env's action scale)."""
    units = np.array([a for _, a in ACTION_TABLE], dtype=np.float64)
    return units * np.array([linear_fraction] * 3 + [yaw_fraction])


class DiscreteActions(gym.ActionWrapper):
    def __init__(self, env: gym.Env, linear_fraction: float = 1.0, yaw_fraction: float = 0.5) -> None:
        super().__init__(env)
        if not (0 < linear_fraction <= 1 and 0 < yaw_fraction <= 1):
            raise ValueError(f"fractions ({linear_fraction}, {yaw_fraction}) are invalid: allowed (0, 1]")
        self.commands = action_units(linear_fraction, yaw_fraction).astype(np.float32)
        self.action_space = gym.spaces.Discrete(len(ACTION_TABLE))

    def action(self, action) -> np.ndarray:
        idx = int(action)
        if not 0 <= idx < len(ACTION_TABLE):
            raise ValueError(f"action {action!r} is invalid: allowed 0..{len(ACTION_TABLE) - 1}")
        return self.commands[idx]
