"""The PID tuner's objective is a number for every evaluation: a failed episode scores the worst value."""

import math

import pytest

from studies.harness.metrics import METRICS
from studies.harness.rollout import EpisodeResult
from studies.tune_pid import FAILED_COST, evaluation_cost


def _result(episode: int, failed: bool = False, **metrics: float) -> EpisodeResult:
    values = {name: 1.0 for name in METRICS}
    values.update(length=50.0, mean_range_error=2.0, mean_centering_error_px=25.0)
    values.update(metrics)
    return EpisodeResult("pid", episode, 1000 + episode, {}, values, "failed" if failed else "lost", failed=failed)


def test_a_flown_evaluation_costs_the_formula():
    cost, length = evaluation_cost([_result(0), _result(1, length=100.0)], 100, 8.0, 250.0)
    assert length == pytest.approx(0.75)
    assert cost == pytest.approx(-0.75 + 0.1 * 2.0 / 8.0 + 0.1 * 25.0 / 250.0)


@pytest.mark.parametrize("failed", [
    _result(1, failed=True),  # the controller raised or hung after some steps: its metrics are numbers
    _result(1, failed=True, **{name: 0.0 if name == "length" else math.nan for name in METRICS}),  # it died
])
def test_a_failed_episode_makes_the_evaluation_the_worst_not_nan(failed):
    cost, _ = evaluation_cost([_result(0), failed], 100, 8.0, 250.0)
    assert cost == FAILED_COST
    flown = [evaluation_cost([_result(0, length=n), _result(1, mean_range_error=500.0)], 100, 8.0, 250.0)[0]
             for n in (1.0, 100.0)]
    assert all(c < FAILED_COST for c in flown)  # worse than any flown evaluation, far range errors included


def test_a_target_never_in_view_costs_the_worst_centring():
    cost, _ = evaluation_cost([_result(0, mean_centering_error_px=math.nan)], 100, 8.0, 250.0)
    assert cost == pytest.approx(-0.5 + 0.1 * 2.0 / 8.0 + 0.1)
