"""What a privileged reference sees besides the measurement, and the controllers that may see it.

A study's benchmark controllers see only the perceived box and the chaser's own odometry. A
privileged reference (``studies.reference.oracle``) also sees the true states of both drones and, for a
target flying an open-loop maneuver, the velocity commands it will be given: it says which episodes
a chaser with these limits could have kept, not how a real drone would fly them. The rollout hands
a ``PrivilegedState`` (``privileged_state``) to the reference before each ``act``; nothing else
receives one. It lives above the controller interface: a controller on a drone never sees the truth.
"""

from __future__ import annotations

from abc import abstractmethod
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from controllers.base import ConfigT, Controller
from sim.env import Truth
from sim.targets.base import OpenLoopTarget, Target


@dataclass(frozen=True)
class PrivilegedState:
    """The truth at one control step, world frame ENU, metres and m/s.

    ``target_commands`` holds the target's velocity commands at the next ``lookahead`` control steps
    (rows), or None when the target reacts to the chaser, so its future commands are unknown."""

    camera_position: np.ndarray
    target_position: np.ndarray
    target_velocity: np.ndarray
    target_commands: np.ndarray | None


class PrivilegedController(Controller[ConfigT]):
    """A controller that receives the truth (``observe``) before each ``act``; a reference, shown
    apart from the benchmark controllers in every table."""

    privileged: ClassVar[bool] = True

    @property
    @abstractmethod
    def lookahead(self) -> int:
        """How many control steps of the target's future commands ``observe`` should carry."""

    @abstractmethod
    def observe(self, state: PrivilegedState) -> None:
        """The truth of the step whose measurement the next ``act`` gets."""


def privileged_state(truth: Truth, target: Target | None, t: float, dt: float, lookahead: int) -> PrivilegedState:
    """The state at time ``t``; an open-loop target's commands at ``t, t + dt, ...`` (``lookahead`` of
    them), none for a target that reacts to the chaser (its future depends on what the chaser does)."""
    commands = None
    if isinstance(target, OpenLoopTarget):
        commands = np.array([target.velocity(t + k * dt) for k in range(lookahead)], dtype=np.float64)
    return PrivilegedState(truth.camera_position.copy(), truth.target_position.copy(),
                           truth.target_velocity.copy(), commands)
