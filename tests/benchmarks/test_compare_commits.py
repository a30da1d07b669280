"""The pure parts of benchmarks/compare_commits.py: its argument checks (bad input is one line and exit status
2) and its speed-up table, on fake numbers (no timing)."""

import importlib.util
import sys
from pathlib import Path

import pytest

PATH = Path(__file__).resolve().parents[2] / "benchmarks" / "compare_commits.py"
spec = importlib.util.spec_from_file_location("compare_commits", PATH)
assert spec is not None and spec.loader is not None
cc = importlib.util.module_from_spec(spec)
sys.modules["compare_commits"] = cc  # its dataclass looks its module up there
spec.loader.exec_module(cc)


@pytest.mark.parametrize("argv, words", [
    ([], "the following arguments are required: base"),
    (["HEAD", "--measure", "projected,warp"], "unknown warp"),
    (["HEAD", "--measure", ","], "(none given)"),
    (["HEAD", "--rounds", "0"], "--rounds must be at least 1"),
    (["HEAD", "--full-steps", "-5"], "--full-steps must be at least 1"),
    (["HEAD", "--episodes", "0"], "--episodes must be at least 1"),
    (["HEAD", "--workers", "-1"], "--workers must be 0 or more"),
    (["HEAD", "--rounds", "two"], "invalid int value"),
])
def test_bad_arguments_are_one_line_and_status_2(argv, words, capsys):
    with pytest.raises(SystemExit) as stop:
        cc.parse_args(argv)
    err = capsys.readouterr().err
    assert stop.value.code == 2
    assert words in err and err.count("\n") == 1, err


def _one_line_status_2(capsys, call, *args) -> str:
    with pytest.raises(SystemExit) as stop:
        call(*args)
    err = capsys.readouterr().err
    assert stop.value.code == 2 and err.count("\n") == 1 and err.startswith("compare_commits.py: error: "), err
    return err


def test_a_base_that_is_no_commit_and_a_folder_that_is_no_worktree_are_one_line_and_status_2(capsys, tmp_path):
    assert "base no-such-ref is not a commit" in _one_line_status_2(capsys, cc.resolve_commit, "no-such-ref")
    head = cc.resolve_commit("HEAD")
    assert "is not a worktree of" in _one_line_status_2(capsys, cc.worktree_of, head, tmp_path)
    assert cc.worktree_of(head, tmp_path / "absent") is False


def test_measurements_are_deduplicated_in_the_order_given():
    args = cc.parse_args(["HEAD", "--measure", "job, full,job"])
    assert args.measure == ["job", "full"] and args.base == "HEAD"
    assert cc.parse_args(["HEAD"]).measure == list(cc.MEASURES)


def test_speedup_is_above_one_when_the_new_tree_is_faster_for_rates_and_times():
    rate, time_ = cc.MEASURES["full"], cc.MEASURES["job"]
    assert cc.speedup(rate, 200.0, 400.0) == pytest.approx(2.0)  # twice the steps/s
    assert cc.speedup(time_, 200.0, 100.0) == pytest.approx(2.0)  # half the seconds
    assert cc.speedup(time_, 100.0, 200.0) == pytest.approx(0.5)
    with pytest.raises(ValueError, match="positive"):
        cc.speedup(rate, 0.0, 1.0)


def test_table_reports_medians_ratio_of_medians_and_per_round_range():
    results = {
        "full": {"base": [200.0, 100.0, 210.0], "new": [400.0, 420.0, 300.0]},
        "mpc": {"base": [3.0, 3.3, 2.7], "new": [1.0, 1.1, 0.9]},
    }
    text = cc.table(results, "old", "new")
    header, _rule, full, mpc = text.splitlines()
    assert header.startswith("| measurement | unit | old | new | speed-up |")
    # medians 200 and 400; per-round ratios 2.0, 4.2, 1.43
    assert "| 200 | 400 | 2.00x | 1.43-4.20 | 3 |" in full
    # medians 3.0 ms and 1.0 ms: old/new = 3
    assert "| 3.00 | 1.00 | 3.00x | 3.00-3.00 | 3 |" in mpc


def test_table_refuses_rounds_that_do_not_pair():
    with pytest.raises(ValueError, match="pair up"):
        cc.table({"job": {"base": [1.0, 2.0], "new": [1.0]}}, "old", "new")
