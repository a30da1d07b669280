"""Uncertainty of one controller's numbers: a seeded bootstrap interval of a median, Wilson intervals
of a count, and the interquartile mean over training seeds with a stratified bootstrap interval.

All of it is scipy.stats; what is here decides the settings and the degenerate cases. The bootstrap
uses the percentile method: BCa's acceleration is a jackknife ratio that is undefined when every
jackknife median is equal, which episode lengths (most of them at the step limit) often are.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import ArrayLike
from scipy import stats

LEVEL = 0.95
RESAMPLES = 2000


def _interval(res: Any) -> tuple[float, float]:
    return float(res.confidence_interval.low), float(res.confidence_interval.high)


def median_ci(values: ArrayLike, seed: int | Sequence[int], level: float = LEVEL) -> tuple[float, float]:
    """Percentile-bootstrap interval of the median; a sample of one value (or all equal) is its own interval."""
    v = np.asarray(values, dtype=np.float64)
    if v.size == 0:
        raise ValueError("median_ci needs at least one value")
    if v.size == 1 or np.all(v == v[0]):
        return float(v[0]), float(v[0])
    res = stats.bootstrap((v,), np.median, confidence_level=level, n_resamples=RESAMPLES, method="percentile",
                          rng=np.random.default_rng(seed))
    return _interval(res)


def mean_ci(values: ArrayLike, seed: int | Sequence[int], level: float = LEVEL) -> tuple[float, float]:
    """Percentile-bootstrap interval of the mean (over sequences, say, when frames within one are not
    independent)."""
    v = np.asarray(values, dtype=np.float64)
    if v.size < 2 or np.all(v == v[0]):
        raise ValueError("mean_ci needs two or more values that are not all equal")
    res = stats.bootstrap((v,), np.mean, confidence_level=level, n_resamples=RESAMPLES, method="percentile",
                          rng=np.random.default_rng(seed))
    return _interval(res)


def wilson(count: int, n: int, level: float = LEVEL) -> tuple[float, float]:
    """Wilson score interval of ``count`` successes in ``n`` (it stays inside [0, 1] at 0/n and n/n)."""
    if n <= 0 or not 0 <= count <= n:
        raise ValueError(f"wilson needs 0 <= count <= n and n > 0, got count={count}, n={n}")
    ci = stats.binomtest(count, n).proportion_ci(confidence_level=level, method="wilson")
    return float(ci.low), float(ci.high)


def proportion(count: int, n: int) -> dict[str, Any]:
    """``{"count", "episodes", "fraction", "ci95"}`` for a summary."""
    low, high = wilson(count, n)
    return {"count": count, "episodes": n, "fraction": count / n, "ci95": [low, high]}


def _iqm(*samples: np.ndarray, axis: int = -1) -> np.ndarray:
    return stats.trim_mean(np.concatenate(samples, axis=axis), 0.25, axis=axis)


def iqm_ci(per_seed: Sequence[Sequence[float]], seed: int | Sequence[int], level: float = LEVEL) -> dict[str, Any]:
    """Interquartile mean over seeds x episodes, with an interval that resamples episodes within each
    training seed (scipy's bootstrap resamples each sample on its own: a stratified bootstrap)."""
    samples = tuple(np.asarray(s, dtype=np.float64) for s in per_seed)
    if not samples or any(s.size < 2 for s in samples):
        raise ValueError("iqm_ci needs at least one training seed with two or more episodes each")
    point = float(_iqm(*samples))
    if np.all(np.concatenate(samples) == samples[0][0]):
        return {"iqm": point, "ci95": [point, point], "seeds": len(samples)}
    res = stats.bootstrap(samples, _iqm, confidence_level=level, n_resamples=RESAMPLES, method="percentile",
                          rng=np.random.default_rng(seed))
    return {"iqm": point, "ci95": list(_interval(res)), "seeds": len(samples)}


def _improvement(*pairs: np.ndarray, axis: int = -1) -> np.ndarray:
    diff = np.concatenate(pairs, axis=axis)
    return np.mean((diff > 0) + 0.5 * (diff == 0), axis=axis)


def probability_of_improvement(per_seed_diff: Sequence[Sequence[float]], seed: int | Sequence[int],
                               level: float = LEVEL) -> dict[str, Any]:
    """P(the policy does better than the baseline on the same episode seed), ties counted half.

    ``per_seed_diff[k][i]`` is, for training seed k and episode seed i, how much better the policy did
    (positive: better). The interval resamples episode seeds within each training seed.
    """
    samples = tuple(np.asarray(s, dtype=np.float64) for s in per_seed_diff)
    if not samples or any(s.size < 2 for s in samples):
        raise ValueError("probability_of_improvement needs two or more paired episodes per training seed")
    point = float(_improvement(*samples))
    signs = np.sign(np.concatenate(samples))
    if np.all(signs == signs[0]):  # every pair the same way: nothing for a bootstrap to vary
        return {"probability": point, "ci95": [point, point], "seeds": len(samples)}
    res = stats.bootstrap(samples, _improvement, confidence_level=level, n_resamples=RESAMPLES,
                          method="percentile", rng=np.random.default_rng(seed))
    return {"probability": point, "ci95": list(_interval(res)), "seeds": len(samples)}
