"""The paper's 13 discrete actions, as commands in units of the shared ``Limits``.

One table for the environment's ``DiscreteActions`` wrapper and for learned controllers, so a
policy's action index means the same command in training and in evaluation.

Linear units are one full axis limit (``linear_fraction`` of it), turns are 30 deg/s as in the
paper, which is half the default 60 deg/s yaw-rate limit (``yaw_fraction`` = 0.5). "Top Right"
is up and to the right: +vz, -vy in the FLU level frame.
"""

from __future__ import annotations

import numpy as np

from controllers.base import Limits, VelocityCommand

PAPER_YAW_FRACTION = 0.5  # the paper's 30 deg/s turns, in units of the 60 deg/s yaw-rate limit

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


def check_fractions(linear_fraction: float, yaw_fraction: float) -> None:
    if not (0 < linear_fraction <= 1 and 0 < yaw_fraction <= 1):
        raise ValueError(f"action fractions ({linear_fraction}, {yaw_fraction}) are invalid: allowed (0, 1]")


def action_units(linear_fraction: float = 1.0, yaw_fraction: float = PAPER_YAW_FRACTION) -> np.ndarray:
    """(13, 4) commands of the table in units of the limits (the env's action scale)."""
    check_fractions(linear_fraction, yaw_fraction)
    units = np.array([a for _, a in ACTION_TABLE], dtype=np.float64)
    return units * np.array([linear_fraction] * 3 + [yaw_fraction])


def action_commands(limits: Limits, linear_fraction: float = 1.0,
                    yaw_fraction: float = PAPER_YAW_FRACTION) -> list[VelocityCommand]:
    """The table as velocity commands under ``limits``: what action ``i`` asks the chaser to do."""
    return [VelocityCommand.from_array(row * limits.as_array())
            for row in action_units(linear_fraction, yaw_fraction)]
