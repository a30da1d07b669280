"""The bar's nominal half on the 100-episode held-out sets: the case-study seeds' 25 episodes are
the bar's own test, and too few to resolve a 0.2 m miss, so the same two numbers are shown where
each set has four times as many episodes, with their intervals and the paired test on kept."""

from __future__ import annotations

import statistics
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from controllers.policy_file import same_tensors
from controllers.typed_config import load_yaml
from studies.harness.intervals import wilson
from studies.harness.paired_tests import mcnemar_exact
from studies.harness.study_folder import study_flew
from studies.harness.results import read_episodes
from studies.reporting.formats import num, pvalue, table
from studies.reporting.ppo_tables import BAR_DISTANCE_M, on_seeds
from studies.reporting.sources import SourceError, study_summary

CSV_ROUNDING_M = 1e-4  # episodes.csv keeps distances to about 1e-6 m, the summary at full precision


@dataclass(frozen=True)
class HeldOutSet:
    """One held-out set: the shipped policy's study and the PID's, flown on the same ``seeds``."""

    ppo: Path
    pid: Path
    seeds: Sequence[int]


def heldout_bar_table(root: Path, shipped: Path, sets: dict[str, HeldOutSet]) -> str:
    """Per set: kept (Wilson 95 %) by the shipped policy and the PID, the discordant pairs with the
    exact McNemar p, and the policy's median average distance (bootstrap 95 %) against the cap.
    Each policy study must have flown ``shipped``'s tensors: a new policy makes the table fail, not lie."""
    limit = BAR_DISTANCE_M["nominal"]
    rows = []
    for label, s in sets.items():
        _check_flew(root, s.ppo, shipped)
        ppo = sorted(on_seeds(read_episodes(s.ppo / "episodes.csv"), "ppo", s.seeds, s.ppo), key=lambda r: r.seed)
        pid = sorted(on_seeds(read_episodes(s.pid / "episodes.csv"), "pid", s.seeds, s.pid), key=lambda r: r.seed)
        kept_ppo, kept_pid = ([r.termination == "max_steps" for r in x] for x in (ppo, pid))
        test = mcnemar_exact(kept_pid, kept_ppo)
        median = statistics.median(r.metrics["avg_distance"] for r in ppo)
        m = study_summary(s.ppo)["controllers"]["ppo"]["metrics"]["avg_distance"]
        if m["n"] != len(ppo) or abs(m["median"] - median) > CSV_ROUNDING_M:
            raise SourceError(f"{s.ppo}/summary.json is not of its episodes.csv: run studies/summarize_study.py")
        low, high = m["median_ci"]  # the study's own seeded bootstrap
        rows.append([label, f"{min(s.seeds)}-{max(s.seeds)}", _kept(kept_ppo), _kept(kept_pid),
                     f"{test['b_only']} / {test['a_only']} ({pvalue(test['p'])})",
                     f"{num(median)} m ({num(low)}-{num(high)})", "yes" if median <= limit else "no"])
    return table(["held-out nominal set, full pipeline", "seeds", "shipped policy kept (95 % CI)", "PID kept",
                  "kept by the policy only / by the PID only (exact McNemar p)",
                  "policy's median avg distance (95 % CI)", f"within the {limit:g} m bar"], rows)


def _kept(kept: list[bool]) -> str:
    low, high = wilson(sum(kept), len(kept))
    return f"{sum(kept)}/{len(kept)} ({low:.2f}-{high:.2f})"


def _check_flew(root: Path, study: Path, shipped: Path) -> None:
    """The study flew ``shipped``: the policy file its config names has the same tensors, or, flown on
    the default policy, the file its ``study.json`` recorded has the shipped file's hash (committed
    for such studies: see .gitignore)."""
    policy = load_yaml(study / "config.yaml")["study"]["controller_config"].get("ppo", {}).get("policy")
    flew = same_tensors(root / policy, shipped) if policy else study_flew(study, shipped)
    if not flew:
        raise SourceError(f"{study} did not fly the shipped policy {shipped}: fly it again on these seeds")
