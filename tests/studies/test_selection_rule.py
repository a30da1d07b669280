"""The per-run selection rule: kept counts up to the PID's held-out share, then closeness to d*."""

from pathlib import Path

import pytest

from studies.figures.learning_curves import selected
from studies.reporting.experiments import experiment_path, read_experiment
from studies.training.ppo_selection import SelectionScore
from studies.training.selection_protocol import SELECTION_BAR, SelectionBarError, selection_key

ROOT = Path(__file__).resolve().parents[2]


def row(step: int, kept: int, error: float) -> dict[str, float]:
    return {"timesteps": step, "kept": kept, "episodes": 20, "mean_abs_error": error}


# a three-seed recipe's held-out evaluations at 250k, 450k, 950k and 1e6 steps (one run's evaluations.csv)
CURVE = [row(250_000, 14, 3.5405), row(450_000, 10, 2.5476), row(950_000, 14, 2.4449), row(1_000_000, 17, 3.1751)]


def test_the_default_bar_is_the_share_the_pid_keeps_on_the_held_out_episodes():
    pid = read_experiment(experiment_path(ROOT, "pid_baselines"))["result"]["heldout_pid"]
    assert pid["pid_kept"] / pid["episodes"] == SELECTION_BAR  # 12/20: exact, both are counts of the same 20 episodes


def test_at_or_above_the_bar_only_closeness_counts():
    assert selected(CURVE)["timesteps"] == 950_000  # 14/20 at 2.44 m beats 17/20 at 3.18 m: both clear 12/20
    # 10/20 is below the bar: closer (2.55 m) does not make up for the two targets fewer than the PID
    assert selected([row(450_000, 10, 2.5476), row(250_000, 14, 3.5405)])["timesteps"] == 250_000


def test_below_the_bar_more_kept_wins_and_a_bar_of_one_is_the_earlier_rule():
    assert selected([row(1, 9, 1.0), row(2, 11, 5.0)])["timesteps"] == 2
    assert selected(CURVE, bar=1.0)["timesteps"] == 1_000_000  # most kept first: the policy shipped before the bar
    assert selected([row(1, 14, 3.0), row(2, 14, 3.0)])["timesteps"] == 1  # the earliest of ties


def test_the_score_and_the_rows_agree():
    score = SelectionScore(950_000, 20, 14, 2.4449, 789.0, 1098.79)
    assert score.key() == selection_key(14, 20, 2.4449) == (0.6, -2.4449)


@pytest.mark.parametrize("bar", [0.0, -0.1, 1.5])
def test_a_bar_outside_the_unit_interval_is_refused(bar):
    with pytest.raises(SelectionBarError, match=f"selection bar {bar} is invalid: allowed .*\\(0, 1\\]"):
        selection_key(14, 20, 2.0, bar)
