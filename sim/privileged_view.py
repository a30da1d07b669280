"""The truth a privileged reference receives (``controllers.privileged``), built from a step's truth."""

from __future__ import annotations

import numpy as np

from controllers.privileged import PrivilegedState
from sim.env import Truth
from sim.targets.base import OpenLoopTarget, Target


def privileged_state(truth: Truth, target: Target | None, t: float, dt: float, lookahead: int) -> PrivilegedState:
    """The state at time ``t``; an open-loop target's commands at ``t, t + dt, ...`` (``lookahead`` of
    them), none for a target that reacts to the chaser (its future depends on what the chaser does)."""
    commands = None
    if isinstance(target, OpenLoopTarget):
        commands = np.array([target.velocity(t + k * dt) for k in range(lookahead)], dtype=np.float64)
    return PrivilegedState(truth.camera_position.copy(), truth.target_position.copy(),
                           truth.target_velocity.copy(), commands)
