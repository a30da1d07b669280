"""A training run's candidate checkpoints flown again on an experiment's seeds, and the choice among
them by the experiment's selection rule (``studies/evaluate_ppo.py`` is its command line).

A candidate is a checkpoint a run evaluated while it trained (``evaluations.csv``): each run's best
``k`` by its own score, and for a fine-tune (a run begun with ``--init``) its step 0, the start. Each
is flown as the run flies it: its observation normalisation frozen from its checkpoint, its action
table's turn rate the run's. Seeds are checked before anything flies: the selection seeds share none
with the case-study seeds, and the held-out seeds none with the selection seeds.
"""

from __future__ import annotations

from collections.abc import Collection, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from controllers.typed_config import ConfigError
from studies.training.ppo_selection import SelectionScore, read_scores
from studies.training.selection_protocol import CASE_STUDY_SEEDS, check_bar, selection_key


class SeedOverlapError(ConfigError):
    """Seeds meant to be apart (selection and case study, selection and held-out) share episodes."""


@dataclass(frozen=True)
class Candidate:
    """A run's checkpoint at ``step``, with the score the run gave it while training."""

    run: Path
    step: int
    training_score: SelectionScore

    @property
    def label(self) -> str:
        return f"{self.run.name}@{self.step}"


def check_apart(selection: Collection[int], case_study: Collection[int] = CASE_STUDY_SEEDS,
                heldout: Collection[int] = ()) -> None:
    """Refuse selection seeds that touch the case-study seeds (selecting on them would be peeking) or
    held-out seeds that touch the selection seeds (a held-out flight must not have chosen anything)."""
    shared = sorted(set(selection) & set(case_study))
    if shared:
        raise SeedOverlapError(f"selection seeds {shared[0]}-{shared[-1]} are case-study seeds: "
                               "allowed only selection seeds apart from the case studies'")
    shared = sorted(set(heldout) & set(selection))
    if shared:
        raise SeedOverlapError(f"held-out seeds {shared[0]}-{shared[-1]} took part in the selection: "
                               "allowed only held-out seeds apart from the selection seeds")


def training_scores(run: Path) -> list[SelectionScore]:
    """The run's own evaluations (``evaluations.csv``), in step order; a damaged file is a
    ResultsFileError naming it and the line."""
    path = run / "evaluations.csv"
    if not path.is_file():
        raise ConfigError(f"{run} is not a training run folder: its evaluations.csv is missing")
    return read_scores(path)


def candidates(run: Path, k: int, bar: float) -> list[Candidate]:
    """The run's ``k`` best evaluated checkpoints by its own score (earliest of ties), and its start
    when it began from another policy's tensors; only checkpoints still on disk."""
    from studies.training.ppo_setup import checkpoint_path, load_setup

    if k < 1:
        raise ConfigError(f"--candidates {k} is invalid: allowed 1 or more")
    scores = [s for s in training_scores(run) if checkpoint_path(run, s.timesteps).is_file()]
    if not scores:
        raise ConfigError(f"{run} keeps no checkpoint of an evaluated step: nothing to fly")
    best = sorted(scores, key=lambda s: (s.key(bar), -s.timesteps), reverse=True)[:k]
    if load_setup(run).init and not any(s.timesteps == 0 for s in best):
        best += [s for s in scores if s.timesteps == 0]
    return [Candidate(run, s.timesteps, s) for s in sorted(best, key=lambda s: s.timesteps)]


def fly(candidate: Candidate, seeds: Sequence[int], max_steps: int) -> SelectionScore:
    """The candidate's deterministic policy on one nominal episode per seed."""
    import torch

    from controllers.ppo import load_policy
    from studies.training.ppo_selection import evaluate, evaluation_config
    from studies.training.ppo_setup import checkpoint_normalization, checkpoint_path, load_setup

    torch.set_num_threads(1)
    setup = load_setup(candidate.run)
    checkpoint = checkpoint_path(candidate.run, candidate.step)
    norm = checkpoint_normalization(checkpoint)
    policy = load_policy(checkpoint, setup.card({}, norm))

    def choose(obs: Any) -> int:
        x = norm.apply(obs) if norm is not None else obs
        return int(policy.predict(x, deterministic=True)[0])

    return evaluate(choose, evaluation_config(setup.env_config(), max_steps), seeds, candidate.step,
                    setup.training.yaw_fraction)


def chosen(scored: Sequence[tuple[Candidate, SelectionScore]], bar: float) -> tuple[Candidate, SelectionScore]:
    """The best by the selection rule (kept up to ``bar``, then closeness to d*); ties go to the
    earliest step, then the run listed first."""
    check_bar(bar)
    if not scored:
        raise ConfigError("no candidate was flown: nothing to choose from")
    order = {id(c): i for i, (c, _) in enumerate(scored)}
    return max(scored, key=lambda cs: (selection_key(cs[1].kept, cs[1].episodes, cs[1].mean_abs_error, bar),
                                       -cs[0].step, -order[id(cs[0])]))


def recorded_path(run: Path, root: Path) -> str:
    """``run`` as an experiment file under ``root`` records it: relative to ``root`` when inside it,
    else absolute, so a reader resolving it against ``root`` finds it from any current folder."""
    absolute, base = Path(run).resolve(), Path(root).resolve()
    return (absolute.relative_to(base) if absolute.is_relative_to(base) else absolute).as_posix()


def recorded_run(text: str, root: Path) -> Path:
    """A run folder an experiment file under ``root`` records (``recorded_path``), as a path to it."""
    return Path(root).resolve() / text


def score_record(candidate: Candidate, score: SelectionScore, root: Path) -> dict[str, Any]:
    """A flown candidate as an experiment file under ``root`` records it."""
    return {"run": recorded_path(candidate.run, root), "step": candidate.step, "kept": f"{score.kept}/{score.episodes}",
            "mean_abs_error_m": round(score.mean_abs_error, 4), "mean_length": round(score.mean_length, 1)}
