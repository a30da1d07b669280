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

import csv
import dataclasses
import io
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from controllers.actions import PAPER_YAW_FRACTION
from controllers.typed_config import read_text_file
from sim.config import EnvConfig
from sim.discrete import DiscreteActions
from sim.env import ActiveTrackingEnv
from studies.harness.results_files import ResultsFileError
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


def _score(row: dict[str, str], path: Path, line: int) -> SelectionScore:
    values: dict[str, float] = {}
    for name in SCORE_HEADER:
        try:
            values[name] = float(row[name])
        except ValueError:
            raise ResultsFileError(f"{path} line {line}: {name} is {row[name]!r}, not a number") from None
        if not math.isfinite(values[name]):
            raise ResultsFileError(f"{path} line {line}: {name} is {row[name]!r}: allowed a finite number")
    kept, episodes = values["kept"], values["episodes"]
    if not (episodes >= 1 and 0 <= kept <= episodes and kept.is_integer() and episodes.is_integer()):
        raise ResultsFileError(f"{path} line {line}: kept {row['kept']} of episodes {row['episodes']}: allowed "
                               "whole numbers with 0 <= kept <= episodes and episodes >= 1")
    return SelectionScore(int(values["timesteps"]), int(episodes), int(kept), values["mean_abs_error"],
                          values["mean_length"], values["mean_return"])


def read_scores(path: Path) -> list[SelectionScore]:
    """A run's ``evaluations.csv``, in its rows' order; a missing file, another header, or a row cut
    short or not numbers is a ResultsFileError naming the file and the line."""
    rows = csv.reader(io.StringIO(read_text_file(Path(path), "evaluations file", ResultsFileError), newline=""))
    header = next(rows, [])
    absent = [name for name in SCORE_HEADER if name not in header]
    if absent:
        raise ResultsFileError(f"{path} has no column {', '.join(absent)}: allowed a header with "
                               f"{', '.join(SCORE_HEADER)} (an evaluations.csv that train_ppo.py wrote)")
    scores = []
    for fields in rows:
        if not fields:  # a blank line, as csv.DictReader skips it
            continue
        if len(fields) != len(header):
            raise ResultsFileError(f"{path} line {rows.line_num} has {len(fields)} fields, the header {len(header)}: "
                                   "the file is cut short or damaged")
        scores.append(_score(dict(zip(header, fields, strict=True)), path, rows.line_num))
    return scores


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
