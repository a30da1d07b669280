"""Choosing the student by the recipe's rule (``studies.distill.recipe``) on seeds of its own.

Each candidate (a DAgger iteration's student) flies ``selection.episodes`` projected episodes per
selection distribution from ``selection.seed`` through the study harness, as a case study flies it;
the scores and the choice are written to the run folder's ``selection.json``.
"""

from __future__ import annotations

import json
import statistics
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

from controllers.atomic_files import write_text_atomic
from controllers.typed_config import ConfigError, from_dict
from studies.distill.dagger import read_progress, student_path
from studies.distill.recipe import Recipe
from studies.harness.run import run_study
from studies.harness.spec import StudySpec


@dataclass(frozen=True)
class Score:
    iteration: int
    kept: dict[str, int]  # per distribution, of selection.episodes
    median_range_error: dict[str, float]  # m: the median over episodes of mean |d - d*|

    @property
    def key(self) -> tuple[float, float, int]:
        """Larger is better: most kept, then the lower mean range error, then the later iteration."""
        return (sum(self.kept.values()), -statistics.fmean(self.median_range_error.values()), self.iteration)


def run_recipe(run: Path) -> Recipe:
    path = run / "recipe.json"
    if not path.is_file():
        raise ConfigError(f"{run} is not a distillation run folder: its recipe.json is missing")
    return from_dict(Recipe, json.loads(path.read_text())["recipe"], "recipe")


def candidates(run: Path, recipe: Recipe) -> list[int]:
    """The last ``selection.candidates`` finished iterations."""
    finished = len(read_progress(run))
    if finished == 0:
        raise ConfigError(f"{run} has no finished iteration: train it first (chasebench train-distilled)")
    return list(range(max(0, finished - recipe.selection.candidates), finished))


def score(run: Path, recipe: Recipe, iteration: int, workers: int, progress: bool) -> Score:
    s = recipe.selection
    kept, error = {}, {}
    for dist in s.distributions:
        spec = StudySpec(controllers=("distilled",), distribution=dist, episodes=s.episodes,
                         max_steps=recipe.max_steps, perception=recipe.perception, seed=s.seed, workers=workers,
                         controller_config={"distilled": {"policy": str(student_path(run, iteration))}})
        results = run_study(spec, progress=progress).episodes
        kept[dist] = sum(r.termination == "max_steps" for r in results)
        error[dist] = statistics.median(r.metrics["mean_range_error"] for r in results)
    return Score(iteration, kept, error)


def select(run: Path, workers: int = 2, progress: bool = True) -> tuple[Score, list[Score]]:
    """Fly every candidate, choose by the rule, record both in ``run/selection.json``."""
    recipe = run_recipe(run)
    scores = [score(run, recipe, i, workers, progress) for i in candidates(run, recipe)]
    best = max(scores, key=lambda sc: sc.key)
    record: dict[str, Any] = {"rule": "most kept (summed over the distributions), then the lower mean of the median "
                                      "mean |d - d*|, then the later iteration",
                              "seeds": {"first": recipe.selection.seed, "episodes": recipe.selection.episodes},
                              "candidates": [asdict(sc) for sc in scores], "chosen": best.iteration}
    write_text_atomic(run / "selection.json", json.dumps(record, indent=1) + "\n")
    return best, scores


def chosen(run: Path) -> int:
    """The iteration ``select`` chose for this run."""
    path = run / "selection.json"
    if not path.is_file():
        raise ConfigError(f"{run} has no selection.json: run chasebench evaluate-distilled {run} first")
    return int(json.loads(path.read_text())["chosen"])
