"""One DAgger episode: the student and the expert share the flight, the expert labels every step.

At each control step the expert (the ``oracle``, given the truth as a study gives it) plans a command;
the chaser flies it with probability ``beta`` (a draw from the episode's own generator) and the
student's otherwise. Either way the student's observation of the step and the expert's command
(over the limits) are recorded, and the expert is told which command was flown, so its next plan
starts from the chaser's real previous command.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from controllers.base import ControllerContext
from controllers.distilled import Distilled
from controllers.student_network import StudentCard, StudentNetwork
from controllers.student_observation import StudentObservation, StudentObservationConfig
from sim.config import EnvConfig
from sim.privileged import privileged_state
from studies.harness.rollout import env_for
from studies.harness.spec import StudySpec
from studies.reference.oracle import Oracle


@dataclass(frozen=True)
class RolloutTask:
    distribution: str
    seed: int
    beta: float  # probability that a step flies the expert's command
    max_steps: int
    perception: str
    observation: StudentObservationConfig
    student: dict[str, np.ndarray] | None = None  # the student's weights; None flies the expert only
    card: dict[str, Any] | None = None  # the student's card (JSON), with the weights


@dataclass(frozen=True)
class Rollout:
    distribution: str
    seed: int
    observations: np.ndarray  # (steps, observation size) float32
    labels: np.ndarray  # (steps, 4) float32: the expert's command over the limits
    kept: bool  # the episode ran to its last step
    student_steps: int  # steps that flew the student's command
    expert_failures: int


_EXPERT: list[Oracle] = []  # one per process: its reset() keeps the built CasADi problem for the same context


def env_config(distribution: str, max_steps: int, perception: str) -> EnvConfig:
    """The environment a case study of these settings flies (the study's own builder)."""
    return StudySpec(controllers=("distilled",), distribution=distribution, max_steps=max_steps,
                     perception=perception).env_config()


def roll(task: RolloutTask) -> Rollout:
    """Fly one episode; the same task gives the same arrays."""
    config = env_config(task.distribution, task.max_steps, task.perception)
    env = env_for(config)
    _, info = env.reset(seed=task.seed)
    sc = config.scenario
    context = ControllerContext(sc.dt, env.intrinsics, sc.desired_distance, env.limits, task.seed)
    if not _EXPERT:
        _EXPERT.append(Oracle())
    expert = _EXPERT[0]
    expert.reset(context)
    student = None
    if task.student is not None and task.card is not None:
        card = StudentCard.from_json(task.card, "the student")
        network = StudentNetwork.from_state(task.student, card, "the student")
        student = Distilled(network=network)
        student.reset(context)
    observation = StudentObservation(task.observation, context)
    rng = np.random.default_rng(task.seed)
    scale = env.limits.as_array()
    observations, labels, student_steps = [], [], 0
    assert env.maneuver is not None
    while True:
        m = info["measurement"]
        obs = observation.push(m)
        observations.append(obs)
        expert.observe(privileged_state(info["truth"], env.maneuver, env.t, sc.dt, expert.lookahead))
        expert_cmd = expert.act(m)
        labels.append(np.clip(expert_cmd.as_array() / scale, -1.0, 1.0))
        cmd = expert_cmd
        if student is not None:
            student_cmd = student.command(obs)
            if rng.random() >= task.beta:
                cmd, student_steps = student_cmd, student_steps + 1
        flown = env.limits.clip(cmd)
        expert.applied(flown)
        _, _, terminated, truncated, info = env.step(env.command_to_action(flown))
        if terminated or truncated:
            break
    return Rollout(task.distribution, task.seed, np.asarray(observations, dtype=np.float32),
                   np.asarray(labels, dtype=np.float32), info["termination"] == "max_steps", student_steps,
                   int(expert.counters["failures"]))
