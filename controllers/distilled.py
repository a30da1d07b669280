"""``distilled``: a small network that imitates the privileged reference from what the drone sees.

The reference (``oracle``: the MPC planning on the true relative state and the target's future
commands) cannot fly a real drone; this student sees only the perceived box and the chaser's own
odometry (``controllers.student_observation``) and was trained with DAgger on the states it visits
itself (``studies/train_distilled.py``). It outputs a continuous velocity command, clipped to the
limits. The shipped student is ``controllers/data/distilled_policy.pt`` with its card beside it;
``policy=PATH`` flies another.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from controllers.base import Controller, ControllerContext, Measurement, VelocityCommand
from controllers.student_network import StudentNetwork, card_path, load_student
from controllers.student_observation import StudentObservation

SHIPPED_STUDENT = Path(__file__).parent / "data" / "distilled_policy.pt"


@dataclass(frozen=True)
class DistilledConfig:
    """``policy``: a student ``.pt`` with its ``.json`` card; empty means the shipped one."""

    policy: str = ""

    def path(self) -> Path:
        return Path(self.policy).expanduser() if self.policy else SHIPPED_STUDENT


class Distilled(Controller[DistilledConfig]):
    name = "distilled"
    Config = DistilledConfig

    def __init__(self, config: DistilledConfig | None = None, network: StudentNetwork | None = None) -> None:
        """``network`` flies an in-memory student (training's rollouts) instead of the config's file."""
        super().__init__(config)
        self.network = network if network is not None else load_student(self.config.path())
        self._observation: StudentObservation | None = None
        self.last_observation: np.ndarray | None = None

    def files(self) -> tuple[Path, ...]:
        path = self.config.path()
        return (path, card_path(path))

    def reset(self, context: ControllerContext) -> None:
        super().reset(context)
        self._observation = StudentObservation(self.network.card.observation, context)
        self._scale = context.limits.as_array()

    def act(self, measurement: Measurement) -> VelocityCommand:
        if self._observation is None:
            raise RuntimeError("Distilled.act() before reset()")
        self.last_observation = self._observation.push(measurement)
        return self.command(self.last_observation)

    def command(self, observation: np.ndarray) -> VelocityCommand:
        """The network's command for an observation (``controllers.student_observation``), clipped to
        the limits; ``act`` builds the observation, training's rollouts pass their own."""
        u = np.clip(self.network(observation), -1.0, 1.0) * self._scale
        return VelocityCommand(float(u[0]), float(u[1]), float(u[2]), float(u[3]))
