"""Choosing the shipped recipe on the held-out seeds, by a rule written down before the runs it judges.

Each run ships its selected checkpoint (``ppo_selection``: most held-out episodes kept up to
the run's selection bar, then the lowest mean |d - d*|; runs from before the bar: most kept
first). A recipe (a named recipe, its ``--set`` changes and its selection bar) scores by the
median over its seeds of those two numbers. It qualifies when its median kept is at least the
PID's on the same held-out episodes (the bar a learned tracker has to clear: lose no more targets
than the PID) and it has at least ``MIN_SEEDS`` seeds; of the qualifying recipes, the one with the
lowest median mean |d - d*| ships, and of its seeds the one whose selected checkpoint scores best
by the run's own rule. Keeping more episodes than the PID earns nothing beyond qualifying: a
policy that keeps every target from 16 m is not tracking at d*. The case-study seeds play no part.
"""

from __future__ import annotations

import csv
import statistics
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from controllers.typed_config import ConfigError, load_yaml
from studies.training.ppo_selection import SELECTION_MAX_STEPS, selection_key, selection_seeds

MIN_SEEDS = 3


@dataclass(frozen=True)
class Baseline:
    """A controller's held-out figures, read from a case study flown on the selection seeds."""

    controller: str
    kept: int
    episodes: int
    mean_abs_error: float


def read_baseline(folder: Path, controller: str = "pid", seeds: Sequence[int] | None = None,
                  controller_config: dict[str, Any] | None = None, perception: str = "projected") -> Baseline:
    """The ``controller`` rows of ``case_study.py --seed 10000 --episodes 20 --perception projected``
    (or of the study of ``seeds``, e.g. the confirmation's, or of another ``perception``, the one a
    fine-tune trained on), flown with no ``--set`` but ``controller_config`` (a candidate policy's
    ``ppo.policy``), summed up (``study_rows`` checks the study).
    """
    rows = study_rows(folder, controller, seeds, controller_config, perception)
    return Baseline(controller, sum(r["termination"] == "max_steps" for r in rows), len(rows),
                    statistics.fmean(float(r["mean_range_error"]) for r in rows))


def study_rows(folder: Path, controller: str = "pid", seeds: Sequence[int] | None = None,
               controller_config: dict[str, Any] | None = None, perception: str = "projected") -> list[dict[str, str]]:
    """``folder``'s ``controller`` episode rows in seed order (``read_baseline``'s arguments).

    Refused unless the study flew exactly those episodes, so the bar and the runs it judges are
    measured on the same targets.
    """
    seeds = list(seeds) if seeds is not None else selection_seeds()
    study = load_yaml(folder / "config.yaml")["study"]
    wanted = {"distribution": "nominal", "perception": perception, "hardware": "none",
              "max_steps": SELECTION_MAX_STEPS, "seed": seeds[0], "episodes": len(seeds)}
    wrong = {k: study.get(k) for k, v in wanted.items() if study.get(k) != v}
    overrides = study.get("controller_config") or {}
    if wrong or study.get("env") or overrides != (controller_config or {}):
        raise ConfigError(f"{folder} is not a study of the held-out episodes: {wrong or 'it overrides configs'}; "
                          f"allowed: {wanted} and controller configs {controller_config or 'none'}")
    with (folder / "episodes.csv").open() as f:
        rows = [r for r in csv.DictReader(f) if r["controller"] == controller]
    if sorted(int(r["seed"]) for r in rows) != seeds:
        raise ConfigError(f"{folder}/episodes.csv has no complete {controller!r} rows for seeds "
                          f"{seeds[0]}-{seeds[-1]}")
    return sorted(rows, key=lambda r: int(r["seed"]))


def recipe_rows(runs: Sequence[dict[str, Any]], baseline: Baseline) -> list[dict[str, Any]]:
    """One row per recipe over its runs (``ppo_runs.run_row`` dicts), with the rule's verdict."""
    groups: dict[tuple[str, str], list[dict[str, Any]]] = {}
    for run in runs:
        if run["selected_step"] is not None:
            groups.setdefault((run["recipe"], run["changes"]), []).append(run)
    rows = []
    for (name, changes), members in groups.items():
        kept = statistics.median(int(r["kept"].split("/")[0]) for r in members)
        error = statistics.median(r["mean_abs_error"] for r in members)
        qualifies = kept >= baseline.kept and len(members) >= MIN_SEEDS
        rows.append({"recipe": name, "changes": changes, "seeds": ",".join(str(r["seed"]) for r in members),
                     "median_kept": kept, "median_mean_abs_error": error, "qualifies": qualifies, "chosen": False})
    qualifying = [r for r in rows if r["qualifies"]]
    if qualifying:
        min(qualifying, key=lambda r: r["median_mean_abs_error"])["chosen"] = True
    return rows


def chosen_run(runs: Sequence[dict[str, Any]], baseline: Baseline) -> dict[str, Any] | None:
    """The run that ships: the chosen recipe's seed with the best held-out score (None: no recipe qualifies)."""
    chosen = [r for r in recipe_rows(runs, baseline) if r["chosen"]]
    if not chosen:
        return None
    members = [r for r in runs if (r["recipe"], r["changes"]) == (chosen[0]["recipe"], chosen[0]["changes"])
               and r["selected_step"] is not None]
    return max(members, key=lambda r: (*_run_key(r), -r["seed"]))


def _run_key(run: dict[str, Any]) -> tuple[float, float]:
    """A run's selected checkpoint scored by the run's own rule (its selection bar; 1: most kept first)."""
    kept, episodes = (int(n) for n in run["kept"].split("/"))
    return selection_key(kept, episodes, run["mean_abs_error"], run.get("bar", 1.0))
