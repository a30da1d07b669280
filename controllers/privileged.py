"""What a privileged reference sees besides the measurement, and the controllers that may see it.

A study's benchmark controllers see only the perceived box and the chaser's own odometry. A
privileged reference (``controllers.oracle``) also sees the true states of both drones and, for a
target flying an open-loop maneuver, the velocity commands it will be given: it says which episodes
a chaser with these limits could have kept, not how a real drone would fly them. The rollout hands
a ``PrivilegedState`` to a ``PrivilegedController`` before each ``act``; nothing else receives one.
"""

from __future__ import annotations

from abc import abstractmethod
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from controllers.base import ConfigT, Controller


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
