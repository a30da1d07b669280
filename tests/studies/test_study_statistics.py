"""The study's intervals and paired tests against cases worked by hand."""

import math

import numpy as np
import pytest

from studies.harness.intervals import iqm_ci, median_ci, probability_of_improvement, proportion, wilson
from studies.harness.metrics import METRICS
from studies.harness.paired_tests import holm, logrank_pair, mcnemar_exact, wilcoxon_pair
from studies.harness.results import summarize
from studies.harness.rollout import EpisodeResult
from studies.harness.survival import curve


def _ep(controller, seed, length, distance=8.0, failed=False, limit=1000):
    metrics = {k: math.nan for k in METRICS} | {"length": float(length), "avg_distance": distance}
    return EpisodeResult(controller, seed, seed, {}, metrics, "max_steps" if length == limit else "lost", failed=failed)


def test_wilson_interval_matches_the_formula():
    # 14/25: p = 0.56, z = 1.95996; centre (p + z^2/2n) / (1 + z^2/n) = 0.55201, half-width
    # z / (1 + z^2/n) * sqrt(p(1-p)/n + z^2/4n^2) = 0.18134 -> [0.3707, 0.7333] (the numbers)
    assert wilson(14, 25) == pytest.approx((0.37067, 0.73334), abs=5e-5)
    assert wilson(21, 25) == pytest.approx((0.65346, 0.93597), abs=5e-5)
    low, high = wilson(0, 25)  # Wilson stays inside [0, 1]; upper z^2/(n + z^2) = 0.13319
    assert low == 0.0 and high == pytest.approx(0.13319, abs=5e-5)
    assert proportion(14, 25) == {"count": 14, "episodes": 25, "fraction": 0.56, "ci95": list(wilson(14, 25))}
    with pytest.raises(ValueError, match="count=26, n=25"):
        wilson(26, 25)


def test_wilcoxon_on_constructed_pairs():
    # every difference positive, n = 6: the exact two-sided p is 2 / 2^6 = 0.03125, r = 1
    t = wilcoxon_pair([1, 2, 3, 4, 5, 6], [2, 4, 6, 8, 10, 12.5])
    assert t["p"] == pytest.approx(0.03125) and t["rank_biserial"] == 1.0 and t["median_difference"] == 3.5
    # differences 1, -2, 3, 4, -5, 6: W+ = 14, W- = 7, r = 7/21; subsets of {1..6} summing to <= 7
    # number 18 (1+1+1+2+2+3+4+4 for sums 0..7), so p = 2 * 18 / 64
    t = wilcoxon_pair([0] * 6, [1, -2, 3, 4, -5, 6])
    assert t["statistic"] == 7 and t["p"] == pytest.approx(36 / 64) and t["rank_biserial"] == pytest.approx(1 / 3)
    # zero differences (both kept to the limit) are dropped; all zero means nothing to test
    t = wilcoxon_pair([1000, 1000, 5], [1000, 1000, 7])
    assert t["nonzero"] == 1 and t["pairs"] == 3
    assert wilcoxon_pair([3, 3], [3, 3])["p"] == 1.0


def test_exact_mcnemar_and_holm():
    # discordant pairs: a alone kept 3, b alone 1 -> two-sided binomial (1 + 4) / 16 * 2 = 0.625
    t = mcnemar_exact([1, 1, 1, 0, 0, 1], [0, 0, 0, 0, 1, 1])
    assert (t["a_only"], t["b_only"]) == (3, 1) and t["p"] == pytest.approx(0.625)
    assert t["difference"] == pytest.approx(2 / 6 - 4 / 6)
    assert mcnemar_exact([1, 0], [1, 0])["p"] == 1.0
    # sorted 0.005 0.01 0.03 0.04 -> x4, x3, x2, x1 = 0.02 0.03 0.06 0.04, then made monotone
    assert holm([0.01, 0.04, 0.03, 0.005]) == pytest.approx([0.03, 0.06, 0.06, 0.02])
    assert holm([0.5, 0.9]) == pytest.approx([1.0, 1.0])


def test_median_interval_is_seeded_and_degenerate_samples_are_their_own_interval():
    values = [1000] * 14 + [60, 70, 80, 90, 100, 120, 130, 140, 150, 200, 620]
    a, b = median_ci(values, 3), median_ci(values, 3)
    assert a == b and a[0] <= np.median(values) <= a[1]
    assert median_ci([1000.0] * 5, 0) == (1000.0, 1000.0)
    with pytest.raises(ValueError):
        median_ci([], 0)


def test_iqm_and_probability_of_improvement():
    # trim 25 % each side of 1..8 -> mean of 3..6 = 4.5; strata 1..4 and 5..8 pooled
    assert iqm_ci([[1, 2, 3, 4], [5, 6, 7, 8]], 0)["iqm"] == pytest.approx(4.5)
    r = iqm_ci([[1, 2, 3, 4], [5, 6, 7, 8]], 0)
    assert r["ci95"][0] <= 4.5 <= r["ci95"][1] and r["seeds"] == 2
    # better, worse, tie, better: (1 + 0 + 0.5 + 1) / 4
    p = probability_of_improvement([[1, -1], [0, 2]], 0)
    assert p["probability"] == pytest.approx(0.625) and p["ci95"][0] <= 0.625 <= p["ci95"][1]
    assert probability_of_improvement([[1, 2], [3, 4]], 0) == {"probability": 1.0, "ci95": [1.0, 1.0], "seeds": 2}


def test_survival_curve_and_logrank():
    eps = [_ep("a", 0, 10), _ep("a", 1, 20), _ep("a", 2, 1000), _ep("a", 3, 1000)]
    c = curve(eps)
    # Kaplan-Meier with no censoring before the losses: 3/4 after step 10, 2/4 after 20, 2/4 at the end
    assert list(c["t"]) == [0, 10, 20, 1000] and list(c["s"]) == [1.0, 0.75, 0.5, 0.5]
    assert np.all(c["low"] <= c["s"]) and np.all(c["s"] <= c["high"])
    assert logrank_pair(eps, eps)["p"] == pytest.approx(1.0)
    never = [_ep("b", i, 1000) for i in range(4)]
    assert logrank_pair(never, never) == {"test": "logrank", "statistic": 0.0, "p": 1.0}
    early = [_ep("c", i, 5 + i) for i in range(12)]
    assert logrank_pair(early, [_ep("b", i, 1000) for i in range(12)])["p"] < 1e-4


def test_summary_holds_intervals_kept_counts_and_holm_corrected_comparisons():
    eps = [_ep("pid", s, 1000 if s < 5 else 50 + s, 8.5 + 0.01 * s) for s in range(10)]
    eps += [_ep("mpc", s, 1000 if s < 9 else 70, 8.9 + 0.01 * s) for s in range(10)]
    eps += [_ep("bad", s, 3, failed=True) for s in range(10)]
    s = summarize(eps, ["pid", "mpc", "bad"], seed=0)
    pid = s["controllers"]["pid"]
    assert pid["kept_to_end"] == proportion(5, 10)
    assert s["controllers"]["bad"]["kept_to_end"]["count"] == 0  # a failed episode was not kept
    lo, hi = pid["metrics"]["length"]["median_ci"]
    assert lo <= pid["metrics"]["length"]["median"] <= hi
    pair = s["comparisons"][0]
    assert (pair["a"], pair["b"], pair["episodes"]) == ("pid", "mpc", 10)
    assert (pair["kept_to_end"]["a_only"], pair["kept_to_end"]["b_only"]) == (0, 4)
    # distance: mpc 0.4 m farther on every seed -> exact p = 2 / 2^10; Holm over the 4 tests of this pair
    # (the pairs with "bad" have no episodes both flew, so they hold no tests)
    assert pair["avg_distance"]["p"] == pytest.approx(2 / 1024)
    assert [c["episodes"] for c in s["comparisons"][1:]] == [0, 0]
    ps = [pair[k]["p"] for k in ("length", "avg_distance", "kept_to_end", "survival")]
    assert [pair[k]["p_holm"] for k in ("length", "avg_distance", "kept_to_end", "survival")] == \
        pytest.approx(holm(ps))
    assert not any(math.isnan(p) for p in ps)
