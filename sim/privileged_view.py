"""The truth a privileged reference receives (``controllers.privileged``), built from a step's truth."""

from __future__ import annotations

import numpy as np

from controllers.privileged import PrivilegedState
from sim.env import Truth
from sim.maneuvers import Maneuver


def privileged_state(truth: Truth, maneuver: Maneuver | None, t: float, dt: float, lookahead: int) -> PrivilegedState:
    """The state at time ``t``; an open-loop maneuver's commands at ``t, t + dt, ...`` (``lookahead``
    of them), none for a maneuver that declares itself ``reactive`` (its future depends on the chaser)."""
    commands = None
    if maneuver is not None and not getattr(maneuver, "reactive", False):
        commands = np.array([maneuver.velocity(t + k * dt) for k in range(lookahead)], dtype=np.float64)
    return PrivilegedState(truth.camera_position.copy(), truth.target_position.copy(),
                           truth.target_velocity.copy(), commands)
