"""Model selection for PPO without peeking: the deterministic policy on held-out seeds.

Every evaluation flies ``SELECTION_EPISODES`` nominal episodes of ``SELECTION_MAX_STEPS`` steps
(the case studies' length) from seed ``SELECTION_SEED``, far from the case-study seeds 0-24,
which never select or tune anything. A checkpoint scores by the episodes it keeps to the end, up
to a bar, then by the mean over episodes of the average |d - d*| (lower is better): a 500-step
evaluation by mean length saturates and cannot tell a policy at 8 m from one at 14 m.

The bar (``SELECTION_BAR``) is the fraction of these episodes the PID keeps (12 of 20,
``results/experiments/pid_baselines.yaml``): a checkpoint that keeps at least as many targets as the
PID qualifies, and of the qualifying ones the closest to d* wins; keeping more earns nothing beyond
the bar. Below the bar, more kept wins. A bar of 1 is the earlier rule, most kept first.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from controllers.actions import PAPER_YAW_FRACTION
from sim.config import EnvConfig
from sim.discrete import DiscreteActions
from sim.env import ActiveTrackingEnv
from studies.training.selection_protocol import (
    SELECTION_BAR,
    SELECTION_MAX_STEPS,
    selection_key,
)


@dataclass(frozen=True)
class SelectionScore:
    timesteps: int
    episodes: int
    kept: int
    mean_abs_error: float
    mean_length: float
    mean_return: float

    def key(self, bar: float = SELECTION_BAR) -> tuple[float, float]:
        """Larger is better: episodes kept up to ``bar``, then closeness to d* (``selection_key``)."""
        return selection_key(self.kept, self.episodes, self.mean_abs_error, bar)

    def row(self) -> tuple[float, ...]:
        return (self.timesteps, self.kept, self.episodes, round(self.mean_abs_error, 4), round(self.mean_length, 1),
                round(self.mean_return, 3))


SCORE_HEADER = ("timesteps", "kept", "episodes", "mean_abs_error", "mean_length", "mean_return")


def evaluation_config(config: EnvConfig, max_steps: int = SELECTION_MAX_STEPS) -> EnvConfig:
    """The training env's config on the nominal distribution at the evaluation's episode length."""
    scenario = dataclasses.replace(config.scenario, distribution="nominal", max_steps=max_steps)
    return dataclasses.replace(config, scenario=scenario)


def evaluate(choose: Callable[[np.ndarray], int], config: EnvConfig, seeds: Sequence[int],
             timesteps: int = 0, yaw_fraction: float = PAPER_YAW_FRACTION) -> SelectionScore:
    """Fly ``choose`` (raw observation -> action index) on one episode per seed, with the action
    table's turns at ``yaw_fraction`` of the yaw-rate limit (the policy's own)."""
    env = DiscreteActions(ActiveTrackingEnv(config), yaw_fraction=yaw_fraction)
    desired = config.scenario.desired_distance
    kept, errors, lengths, returns = 0, [], [], []
    try:
        for seed in seeds:
            obs, _ = env.reset(seed=int(seed))
            err, total, steps = 0.0, 0.0, 0
            while True:
                obs, reward, terminated, truncated, info = env.step(choose(obs))
                err += abs(info["truth"].distance - desired)
                total += float(reward)
                steps += 1
                if terminated or truncated:
                    break
            kept += bool(truncated)
            errors.append(err / steps)
            lengths.append(steps)
            returns.append(total)
    finally:
        env.close()
    return SelectionScore(timesteps, len(seeds), kept, float(np.mean(errors)), float(np.mean(lengths)),
                          float(np.mean(returns)))
