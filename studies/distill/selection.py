"""Choosing the student by the recipe's rule (``studies.distill.recipe``) on seeds of its own.

Each candidate (a DAgger iteration's student) flies ``selection.episodes`` episodes per selection
distribution from ``selection.seed``, with the recipe's perception (projected in the shipped
recipe), through the study harness, as a case study flies it; the scores and the choice are written
to the run folder's ``selection.json``.
"""

from __future__ import annotations

import json
import statistics
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

from controllers.atomic_files import write_text_atomic
from controllers.typed_config import ConfigError, from_dict
from perception.weights_file import sha256_file
from studies.distill.dagger import read_progress, recorded, student_path
from studies.distill.recipe import Recipe
from studies.harness.run import run_study
from studies.harness.spec import StudySpec

RULE = ("most kept (summed over the distributions), then the lower mean of the median mean |d - d*|, "
        "then the later iteration")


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
    """The recipe a run folder was trained with."""
    if not (run / "recipe.json").is_file():
        raise ConfigError(f"{run} is not a distillation run folder: its recipe.json is missing")
    return from_dict(Recipe, recorded(run)["recipe"], "recipe")


def candidates(run: Path, recipe: Recipe) -> list[int]:
    """The last ``selection.candidates`` finished iterations."""
    finished = len(read_progress(run))
    if finished == 0:
        raise ConfigError(f"{run} has no finished iteration: train it first (chasebench train-distilled)")
    return list(range(max(0, finished - recipe.selection.candidates), finished))


def score(run: Path, recipe: Recipe, iteration: int, workers: int, progress: bool) -> Score:
    """One candidate flown on the selection seeds, as a case study flies it."""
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
    flown = [{**asdict(sc), "weights_sha256": sha256_file(student_path(run, sc.iteration))} for sc in scores]
    record: dict[str, Any] = {"rule": RULE, "seeds": {"first": recipe.selection.seed,
                                                      "episodes": recipe.selection.episodes},
                              "finished_iterations": len(read_progress(run)), "candidates": flown,
                              "chosen": best.iteration}
    write_text_atomic(run / "selection.json", json.dumps(record, indent=1) + "\n")
    return best, scores


def chosen(run: Path) -> tuple[int, dict[str, Any]]:
    """The iteration ``select`` chose for this run and the selection's record, refused when the run
    changed after it (more iterations, or the chosen student's file)."""
    path = run / "selection.json"
    if not path.is_file():
        raise ConfigError(f"{run} has no selection.json: run chasebench evaluate-distilled {run} first")
    try:
        record = json.loads(path.read_text())
        iteration = record["chosen"]
        digest = {c["iteration"]: c["weights_sha256"] for c in record["candidates"]}[iteration]
        finished = record["finished_iterations"]
    except (OSError, UnicodeDecodeError, json.JSONDecodeError, KeyError, TypeError) as exc:
        raise ConfigError(f"{path} is not a selection record ({type(exc).__name__}: {exc}): run "
                          f"chasebench evaluate-distilled {run} again") from None
    source = student_path(run, iteration)
    if finished != len(read_progress(run)) or not source.is_file() or sha256_file(source) != digest:
        raise ConfigError(f"{run} changed after its selection (iterations or the chosen student's file): run "
                          f"chasebench evaluate-distilled {run} again")
    return int(iteration), record
