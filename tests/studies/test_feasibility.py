"""Feasible episodes are the reference's kept ones; every controller's share of them is summarised;
the reference's truth carries an open-loop target's future commands and nothing for a reactive one."""

import numpy as np

from controllers.registry import REFERENCE
from sim.maneuvers import SineManeuver
from sim.privileged import privileged_state
from sim.scenarios import distribution
from sim.targets.base import OpenLoopTarget
from studies.harness.metrics import METRICS
from studies.harness.results import summarize, summary_table
from studies.harness.rollout import EpisodeResult


def _episode(controller: str, seed: int, kept: bool) -> EpisodeResult:
    metrics = dict.fromkeys(METRICS, 1.0)
    metrics["length"] = 1000.0 if kept else 300.0
    return EpisodeResult(controller, seed, seed, {"plane": "xy"}, metrics, "max_steps" if kept else "lost")


def _results() -> list[EpisodeResult]:
    oracle = {0: True, 1: True, 2: False, 3: True}
    pid = {0: True, 1: False, 2: False, 3: False}
    return [_episode(REFERENCE, s, k) for s, k in oracle.items()] + [_episode("pid", s, k) for s, k in pid.items()]


def test_kept_of_feasible_counts_the_reference_s_kept_seeds_only():
    summary = summarize(_results(), ["pid", REFERENCE])
    assert summary["feasible"] == {"reference": REFERENCE, "seeds": [0, 1, 3]}
    pid = summary["controllers"]["pid"]
    assert pid["kept_to_end"]["count"] == 1 and pid["kept_to_end"]["episodes"] == 4
    assert (pid["kept_of_feasible"]["count"], pid["kept_of_feasible"]["episodes"]) == (1, 3)
    low, high = pid["kept_of_feasible"]["ci95"]
    assert 0.0 < low < 1 / 3 < high < 1.0  # Wilson's interval around 1 of 3
    assert summary["controllers"][REFERENCE]["kept_of_feasible"]["fraction"] == 1.0
    table = summary_table(summary, ["length"])
    assert "kept of feasible" in table and f"| {REFERENCE} (reference) |" in table


def test_the_reference_is_no_contender_in_the_paired_tests():
    """Flying the reference adds no pair to the Holm family, so the contenders' p-values do not move."""
    two = [_episode("ekf_ibvs", s, s % 2 == 0) for s in range(4)] + _results()
    with_reference = summarize(two, ["pid", "ekf_ibvs", REFERENCE])
    without = summarize([r for r in two if r.controller != REFERENCE], ["pid", "ekf_ibvs"])
    assert [(c["a"], c["b"]) for c in with_reference["comparisons"]] == [("pid", "ekf_ibvs")]
    assert with_reference["comparisons"] == without["comparisons"]


def test_a_reference_that_kept_nothing_labels_nothing_feasible():
    lost = [_episode(REFERENCE, s, False) for s in range(3)] + [_episode("pid", s, True) for s in range(3)]
    summary = summarize(lost, ["pid", REFERENCE])
    assert summary["feasible"]["seeds"] == [] and summary["controllers"]["pid"]["kept_of_feasible"] is None
    assert "| pid |" in summary_table(summary, ["length"]) and "n/a" in summary_table(summary, ["length"])


def test_without_the_reference_there_is_no_feasible_label():
    summary = summarize([r for r in _results() if r.controller == "pid"], ["pid"])
    assert "feasible" not in summary and "kept_of_feasible" not in summary["controllers"]["pid"]
    assert "kept of feasible" not in summary_table(summary, ["length"])


class _Truth:
    camera_position = np.array([0.0, 0.0, 50.0])
    target_position = np.array([8.0, 0.0, 50.0])
    target_velocity = np.array([0.5, 1.0, 0.0])


def test_the_truth_holds_an_open_loop_target_s_commands_and_none_for_a_reactive_one():
    sine = SineManeuver(5.0, 0.1, "xy", 0.5)
    state = privileged_state(_Truth(), sine, 3.0, 0.1, 4)  # type: ignore[arg-type]
    np.testing.assert_array_equal(state.target_commands, [sine.velocity(3.0 + 0.1 * k) for k in range(4)])
    np.testing.assert_array_equal(state.target_velocity, _Truth.target_velocity)

    evasive = distribution("evasive_hard").sample(np.random.default_rng(0))
    assert not isinstance(evasive, OpenLoopTarget)
    assert privileged_state(_Truth(), evasive, 3.0, 0.1, 4).target_commands is None  # type: ignore[arg-type]
