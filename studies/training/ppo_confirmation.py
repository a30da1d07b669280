"""A second look before shipping: the best checkpoints of each seed flown on 100 fresh held-out episodes.

Each run's selection (``ppo_selection``) ranks its checkpoints on 20 episodes. That is noisy: a
count kept of 20 has a binomial standard deviation near 2, and consecutive checkpoints of one run
scored 12, 11, 2 and 8 of 20, so the best of 21 noisy scores is partly luck (the winner's curse).
The confirmation re-flies the ``CONFIRMATION_TOP`` best checkpoints of each seed of the chosen
recipe on ``CONFIRMATION_EPISODES`` nominal episodes from ``CONFIRMATION_SEED``: disjoint from the
selection's seeds (so the first ranking cannot favour them) and from the case studies' 0-24. The
candidate that scores best by the selection's key ships, with the bar set by the PID on the same
100 episodes; ties go to the earliest step, then the lowest seed.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from studies.training.ppo_selection import selection_key

CONFIRMATION_SEED = 10_100
CONFIRMATION_EPISODES = 100
CONFIRMATION_TOP = 3


def confirmation_seeds(episodes: int = CONFIRMATION_EPISODES) -> list[int]:
    return list(range(CONFIRMATION_SEED, CONFIRMATION_SEED + episodes))


def top_checkpoints(evaluations: Sequence[dict[str, float]], bar: float, top: int = CONFIRMATION_TOP
                    ) -> list[dict[str, float]]:
    """A run's ``top`` evaluation rows by its selection key (the earliest of ties first)."""
    if top < 1:
        raise ValueError(f"--top {top} is invalid: allowed >= 1")
    ranked = sorted(evaluations, key=lambda r: (*selection_key(int(r["kept"]), int(r["episodes"]),
                                                               r["mean_abs_error"], bar), -r["timesteps"]),
                    reverse=True)
    return ranked[:top]


@dataclass(frozen=True)
class Candidate:
    """One checkpoint: its run, its selection score (20 episodes) and its confirmation score."""

    run: str
    seed: int
    timesteps: int
    selection_kept: int
    selection_episodes: int
    selection_error: float
    kept: int
    episodes: int
    mean_abs_error: float
    start: bool = False  # flown apart on its own card: a fine-tune's start, or the incumbent (--incumbent)

    def key(self, bar: float) -> tuple[float, float, int, bool, int]:
        """Larger ships: the selection key, then the earliest step, the start, the lowest seed."""
        return (*selection_key(self.kept, self.episodes, self.mean_abs_error, bar), -self.timesteps, self.start,
                -self.seed)


def candidate_name(record: dict[str, Any]) -> str:
    """A candidate's folder name from its card record (``run``, ``timesteps`` and, for a start flown
    apart from its runs' step 0, ``start``)."""
    return f"{record['run']}_start" if record.get("start") else f"{record['run']}_{record['timesteps']}"


def confirmed(candidates: Sequence[Candidate], bar: float) -> Candidate:
    """The candidate that ships: best by the selection key on the confirmation episodes."""
    if not candidates:
        raise ValueError("no candidates to confirm")
    return max(candidates, key=lambda c: c.key(bar))


def start_chain(training: dict[str, Any]) -> list[dict[str, Any]]:
    """A card's training records from the recipe's choice to the shipped weights: ``confirm_ppo.py
    --ship`` keeps what a fine-tune started from under ``start``, which keeps its own start in turn."""
    chain = [training]
    while "start" in chain[-1]:
        chain.append(chain[-1]["start"])
    return chain[::-1]


def shipped_history(training: dict[str, Any]) -> list[dict[str, Any]]:
    """A card's training record and those of the policies it replaced, newest first: a ship over an
    incumbent (``confirm_ppo.py --incumbent``, ``reconfirm_ppo.py``) keeps the card it replaced under
    ``replaces``, which keeps its own in turn."""
    history = [training]
    while "replaces" in history[-1]:
        history.append(history[-1]["replaces"])
    return history
