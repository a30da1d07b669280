"""Every pair of controllers on the same episode seeds: is the difference more than chance?

Per pair, on the seeds where neither episode failed:

- episode length and average distance: the Wilcoxon signed-rank test on the paired differences
  (zero differences dropped, as Wilcoxon did; most length pairs are 1000 against 1000), with the
  matched-pairs rank-biserial correlation as its effect size and the median difference b - a;
- kept to the end: the exact McNemar test, a two-sided binomial test on the discordant pairs;
- survival (time to loss, censored at the step limit): the log-rank test.

Every p-value of a study is one family: ``p_holm`` is Holm's step-down correction over all of them,
so "p_holm < 0.05" holds the chance of any false claim in the study below 5 %. scipy has no Holm
(``false_discovery_control`` is Benjamini-Hochberg), so ``holm`` is the one test written here.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from typing import Any

import numpy as np
from scipy import stats

from studies.harness.rollout import EpisodeResult
from studies.harness.survival import censored, kept_to_end

PAIRED_METRICS = ("length", "avg_distance")


def holm(pvalues: Sequence[float]) -> list[float]:
    """Holm-Bonferroni adjusted p-values, in the input order."""
    p = np.asarray(pvalues, dtype=np.float64)
    m = len(p)
    order = np.argsort(p, kind="stable")
    adjusted = np.empty(m)
    running = 0.0
    for rank, i in enumerate(order):
        running = max(running, min(1.0, (m - rank) * p[i]))
        adjusted[i] = running
    return [float(x) for x in adjusted]


def wilcoxon_pair(a: Sequence[float], b: Sequence[float]) -> dict[str, Any]:
    """Signed-rank test of b - a; ``rank_biserial`` in [-1, 1], positive when b is larger."""
    d = np.asarray(b, dtype=np.float64) - np.asarray(a, dtype=np.float64)
    nonzero = d[d != 0]
    out: dict[str, Any] = {"test": "wilcoxon", "pairs": int(d.size), "nonzero": int(nonzero.size),
                           "median_difference": float(np.median(d)) if d.size else math.nan}
    if nonzero.size == 0:
        return {**out, "statistic": 0.0, "p": 1.0, "rank_biserial": 0.0}
    res = stats.wilcoxon(nonzero)
    ranks = stats.rankdata(np.abs(nonzero))
    plus, minus = float(ranks[nonzero > 0].sum()), float(ranks[nonzero < 0].sum())
    return {**out, "statistic": float(res.statistic), "p": float(res.pvalue),
            "rank_biserial": (plus - minus) / (plus + minus)}


def mcnemar_exact(a_kept: Sequence[bool], b_kept: Sequence[bool]) -> dict[str, Any]:
    """Exact McNemar: of the pairs where only one kept the target, is either side more often the one?"""
    a = np.asarray(a_kept, dtype=bool)
    b = np.asarray(b_kept, dtype=bool)
    a_only, b_only = int(np.sum(a & ~b)), int(np.sum(b & ~a))
    p = 1.0 if a_only + b_only == 0 else float(stats.binomtest(b_only, a_only + b_only, 0.5).pvalue)
    return {"test": "mcnemar_exact", "pairs": int(a.size), "a_only": a_only, "b_only": b_only,
            "difference": float(b.mean() - a.mean()) if a.size else math.nan, "p": p}


def logrank_pair(a: Sequence[EpisodeResult], b: Sequence[EpisodeResult]) -> dict[str, Any]:
    """Log-rank test of the two survival curves (no loss in either: nothing to test, p = 1)."""
    ca, cb = censored(a), censored(b)
    if ca.num_censored() == len(a) and cb.num_censored() == len(b):
        return {"test": "logrank", "statistic": 0.0, "p": 1.0}
    res = stats.logrank(ca, cb)
    return {"test": "logrank", "statistic": float(res.statistic), "p": float(res.pvalue)}


def _paired(results: Sequence[EpisodeResult], a: str, b: str) -> tuple[list[EpisodeResult], list[EpisodeResult]]:
    by_seed = {(r.controller, r.seed): r for r in results if not r.failed}
    seeds = sorted(s for (c, s) in by_seed if c == a and (b, s) in by_seed)
    return [by_seed[(a, s)] for s in seeds], [by_seed[(b, s)] for s in seeds]


def compare(results: Sequence[EpisodeResult], controllers: Sequence[str]) -> list[dict[str, Any]]:
    """One entry per pair (a before b in study order), every test's ``p_holm`` over the whole list."""
    pairs = []
    for a, b in itertools.combinations(controllers, 2):
        ra, rb = _paired(results, a, b)
        entry: dict[str, Any] = {"a": a, "b": b, "episodes": len(ra)}
        if ra:
            for metric in PAIRED_METRICS:
                entry[metric] = wilcoxon_pair([r.metrics[metric] for r in ra], [r.metrics[metric] for r in rb])
            entry["kept_to_end"] = mcnemar_exact([kept_to_end(r) for r in ra], [kept_to_end(r) for r in rb])
            entry["survival"] = logrank_pair(ra, rb)
        pairs.append(entry)
    tests = [t for e in pairs for t in e.values() if isinstance(t, dict)]
    for t, p in zip(tests, holm([t["p"] for t in tests]), strict=True):
        t["p_holm"] = p
    return pairs
