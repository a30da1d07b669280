"""The shipped policy against the project's bar: on the case-study seeds, and on the 100-episode
held-out sets (four times as many episodes, so a 0.2 m miss is resolved or not), with intervals and
the paired test on kept. The bar, the seeds and the held-out studies come from the experiment file
of kind ``shipped_policy_bar``; a held-out set counts only while the shipped file is the one it flew.
"""

from __future__ import annotations

import statistics
from collections.abc import Collection
from pathlib import Path
from typing import Any

from studies.harness.content_hash import sha256_file
from studies.harness.intervals import wilson
from studies.harness.paired_tests import mcnemar_exact
from studies.harness.results import read_episodes
from studies.harness.rollout import EpisodeResult
from studies.reporting.experiment_fields import seed_range
from studies.reporting.formats import num, pvalue, table
from studies.reporting.sources import SourceError, study_summary

BAR_KIND = "shipped_policy_bar"
CSV_ROUNDING_M = 1e-4  # episodes.csv keeps distances to about 1e-6 m, the summary at full precision


def on_seeds(episodes: list[EpisodeResult], controller: str, seeds: Collection[int], source: Path
             ) -> list[EpisodeResult]:
    """``controller``'s episodes on exactly ``seeds``, every one finished, or a SourceError naming the gap."""
    rows = [r for r in episodes if r.controller == controller and r.seed in seeds and not r.failed]
    missing = sorted(set(seeds) - {r.seed for r in rows})
    if missing or len(rows) != len(set(seeds)):
        raise SourceError(f"{source} lacks finished {controller} episodes for seeds {missing[:5]}")
    return rows


def _bold(text: str, bold: bool) -> str:
    return f"**{text}**" if bold else text


def bar_table(fronts: dict[str, dict[str, Path]], bar: dict[str, Any]) -> str:
    """The shipped policy against the bar, per front-end (label -> distribution -> headline study), on
    the bar's seeds: episodes kept against the PID's on the same episodes, and the median average
    distance against the bar's limit. Bold marks a miss; high_amp is reported, not judged."""
    seeds = seed_range(bar["seeds"])
    limits: dict[str, float] = bar["median_avg_distance_m"]
    rows = []
    for label, folders in fronts.items():
        cells, met = [], True
        for dist, limit in limits.items():
            episodes = read_episodes(folders[dist] / "episodes.csv")
            ppo, pid = (on_seeds(episodes, c, seeds, folders[dist]) for c in ("ppo", "pid"))
            kept_ppo, kept_pid = (sum(r.termination == "max_steps" for r in x) for x in (ppo, pid))
            median = statistics.median(r.metrics["avg_distance"] for r in ppo)
            ok_kept, ok_distance = kept_ppo >= kept_pid, median <= limit
            met = met and ok_kept and ok_distance
            cells += [_bold(f"{kept_ppo}/{len(ppo)}", not ok_kept) + f" ({kept_pid}/{len(pid)})",
                      _bold(f"{num(median)} m", not ok_distance) + f" (bar {limit:g})"]
        rows.append([label, *cells, "yes" if met else "no"])
    head = [h for d in limits for h in (f"{d} kept (PID)", f"{d} median avg distance")]
    return table([f"shipped policy, seeds {seeds[0]}-{seeds[-1]}", *head, "meets"], rows)


def heldout_bar_table(root: Path, shipped: Path, sets: list[dict[str, Any]], limit: float) -> str:
    """Per held-out set: kept (Wilson 95 %) by the shipped policy and the PID, the discordant pairs with
    the exact McNemar p, and the policy's median average distance (bootstrap 95 %) against ``limit``.
    Each set records the sha256 of the policy file it flew: another shipped file fails the table."""
    digest = sha256_file(shipped)
    rows = []
    for s in sets:
        seeds = seed_range(s["seeds"])
        if s["policy_sha256"] != digest:
            raise SourceError(f"held-out set {s['label']!r} flew a policy with sha256 {s['policy_sha256'][:12]}..., "
                              f"not the shipped {shipped}: fly it again on seeds {seeds[0]}-{seeds[-1]}")
        ppo_folder, pid_folder = root / s["ppo"], root / s["pid"]
        ppo = sorted(on_seeds(read_episodes(ppo_folder / "episodes.csv"), "ppo", seeds, ppo_folder),
                     key=lambda r: r.seed)
        pid = sorted(on_seeds(read_episodes(pid_folder / "episodes.csv"), "pid", seeds, pid_folder),
                     key=lambda r: r.seed)
        kept_ppo, kept_pid = ([r.termination == "max_steps" for r in x] for x in (ppo, pid))
        test = mcnemar_exact(kept_pid, kept_ppo)
        median = statistics.median(r.metrics["avg_distance"] for r in ppo)
        m = study_summary(ppo_folder)["controllers"]["ppo"]["metrics"]["avg_distance"]
        if m["n"] != len(ppo) or abs(m["median"] - median) > CSV_ROUNDING_M:
            raise SourceError(f"{ppo_folder}/summary.json is not of its episodes.csv: run studies/summarize_study.py")
        low, high = m["median_ci"]  # the study's own seeded bootstrap
        rows.append([s["label"], f"{seeds[0]}-{seeds[-1]}", _kept(kept_ppo), _kept(kept_pid),
                     f"{test['b_only']} / {test['a_only']} ({pvalue(test['p'])})",
                     f"{num(median)} m ({num(low)}-{num(high)})", "yes" if median <= limit else "no"])
    return table(["held-out nominal set, full pipeline", "seeds", "shipped policy kept (95 % CI)", "PID kept",
                  "kept by the policy only / by the PID only (exact McNemar p)",
                  "policy's median avg distance (95 % CI)", f"within the {limit:g} m bar"], rows)


def _kept(kept: list[bool]) -> str:
    low, high = wilson(sum(kept), len(kept))
    return f"{sum(kept)}/{len(kept)} ({low:.2f}-{high:.2f})"
