"""The selection protocol's constants and rule, light enough for a command line's options.

How a PPO checkpoint is chosen without peeking (``studies/training/ppo_selection.py`` flies it):
the episodes, their seeds, the bar, and the key that orders checkpoints.
"""

from __future__ import annotations

from controllers.typed_config import ConfigError

SELECTION_SEED = 10_000
SELECTION_EPISODES = 20
SELECTION_MAX_STEPS = 1000
CASE_STUDY_SEEDS = range(0, 25)  # studies/case_study.py's default seeds: never used to select
SELECTION_BAR = 0.6  # the PID keeps 12 of the 20 held-out episodes (a test reads it from the committed study)


class SelectionBarError(ConfigError):
    """A selection bar outside (0, 1]."""


def check_bar(bar: float, name: str = "selection bar") -> float:
    if not 0 < bar <= 1:
        raise SelectionBarError(f"{name} {bar} is invalid: allowed a fraction of the episodes in (0, 1]")
    return bar


def selection_key(kept: int, episodes: int, mean_abs_error: float, bar: float = SELECTION_BAR) -> tuple[float, float]:
    """Larger is better: the fraction kept, counted up to ``bar``, then closeness to d*."""
    return min(kept / episodes, check_bar(bar)), -mean_abs_error


def selection_seeds(episodes: int = SELECTION_EPISODES) -> list[int]:
    return list(range(SELECTION_SEED, SELECTION_SEED + episodes))
