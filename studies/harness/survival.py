"""Episode length as what it is: a time to loss, right-censored at the step limit.

An episode that reaches the limit was not lost; we only know it would have lasted at least that
long. A box plot of lengths mixes the two; a Kaplan-Meier curve (``scipy.stats.ecdf`` on
``CensoredData``) shows the fraction of episodes still tracking at each time.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from scipy import stats

from studies.harness.rollout import EpisodeResult

KEPT = "max_steps"


def kept_to_end(r: EpisodeResult) -> bool:
    """Tracked until the step limit (a failed episode, one whose controller raised or hung, was not)."""
    return r.termination == KEPT and not r.failed


def censored(results: Sequence[EpisodeResult]) -> stats.CensoredData:
    """Lengths in steps: a loss or a crash is an event, reaching the limit censors."""
    lengths = np.array([r.metrics["length"] for r in results], dtype=np.float64)
    kept = np.array([kept_to_end(r) for r in results], dtype=bool)
    return stats.CensoredData(uncensored=lengths[~kept], right=lengths[kept])


def curve(results: Sequence[EpisodeResult]) -> dict[str, Any]:
    """Kaplan-Meier survival with its 95 % pointwise interval; ``t`` in steps, starting at 0."""
    data = censored(results)
    if data.num_censored() == len(results):
        t = np.array([0.0, max(r.metrics["length"] for r in results)])
        return {"t": t, "s": np.ones(2), "low": np.ones(2), "high": np.ones(2)}
    sf = stats.ecdf(data).sf
    ci = sf.confidence_interval(0.95)
    t = np.concatenate([[0.0], sf.quantiles])
    end = max(r.metrics["length"] for r in results)
    if end > t[-1]:
        t = np.append(t, end)
    return {"t": t, "s": sf.evaluate(t), "low": np.nan_to_num(ci.low.evaluate(t), nan=0.0),
            "high": np.nan_to_num(ci.high.evaluate(t), nan=1.0)}
