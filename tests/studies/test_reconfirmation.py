"""The second look at one PPO candidate on fresh episodes: the rule's three tests, and its CLI."""

from pathlib import Path

import pytest
from forked_cli import run_many

from controllers.atomic_files import dump_yaml
from controllers.policy_file import same_tensors
from studies.training.ppo_confirmation import confirmation_seeds
from studies.training.ppo_selection import selection_seeds
from studies.training.reconfirmation import Flown, reconfirmation_seeds, reconfirmed

ROOT = Path(__file__).resolve().parents[2]
SEEDS = tuple(range(10))


def flown(name: str, kept: int, distance: float = 9.0, lost_first: bool = False) -> Flown:
    """``kept`` of 10 episodes kept, the first ones lost when ``lost_first`` (else the last ones)."""
    keep = [i >= 10 - kept for i in range(10)] if lost_first else [i < kept for i in range(10)]
    return Flown(name, SEEDS, tuple(keep), (distance,) * 10)


def test_the_fresh_episodes_are_disjoint_from_every_other_set():
    """A second look is only worth its p-value on episodes that picked nothing: not the selection's,
    not the confirmation's, not the case studies' 0-99."""
    fresh = set(reconfirmation_seeds())
    assert len(fresh) == 100
    assert not fresh & set(selection_seeds()) and not fresh & set(confirmation_seeds()) and not fresh & set(range(100))


def test_a_candidate_replaces_only_when_it_keeps_more_by_a_resolved_margin_as_many_as_the_pid_and_close():
    pid = flown("pid", 2)
    shipped = flown("shipped", 2)  # keeps episodes 0 and 1
    # 8 against 0 discordant episodes: exact McNemar p = 2 * 0.5 ** 8 = 0.0078
    best = reconfirmed(pid, shipped, flown("c", 10, 9.5))
    assert (best.candidate_only, best.incumbent_only) == (8, 0) and best.p == pytest.approx(0.0078125)
    assert best.replaces
    # more kept, but 3 against 0 gives p = 0.25: not resolved
    assert not reconfirmed(pid, shipped, flown("c", 5)).more_than_incumbent
    # resolved, but farther than the 10 m bar on the median
    far = reconfirmed(pid, shipped, flown("c", 10, 10.01))
    assert far.more_than_incumbent and not far.close_enough and not far.replaces
    # resolved over the shipped policy, but fewer than the PID
    below = reconfirmed(flown("pid", 10), shipped, flown("c", 9, 9.0))
    assert below.more_than_incumbent and not below.at_least_pid and not below.replaces
    # the same count, kept on other episodes, is no gain whatever the discordance
    swapped = reconfirmed(pid, flown("shipped", 5), flown("c", 5, lost_first=True))
    assert (swapped.candidate_only, swapped.incumbent_only) == (5, 5) and not swapped.replaces


def test_studies_of_different_episodes_are_refused():
    other = Flown("c", tuple(range(1, 11)), (True,) * 10, (9.0,) * 10)
    with pytest.raises(ValueError, match="different episodes"):
        reconfirmed(flown("pid", 2), flown("shipped", 2), other)


def _study(folder: Path, controller: str, kept: int, config: dict | None = None, seed: int = 10200) -> Path:
    folder.mkdir(parents=True)
    dump_yaml({"study": {"controllers": [controller], "distribution": "nominal", "episodes": 10, "max_steps": 1000,
                         "perception": "yolo_kcf", "hardware": "none", "seed": seed, "env": {},
                         "controller_config": config or {}}}, folder / "config.yaml")
    rows = ["controller,seed,avg_distance,termination"]
    rows += [f"{controller},{seed + i},9.0,{'max_steps' if i < kept else 'lost'}" for i in range(10)]
    (folder / "episodes.csv").write_text("\n".join(rows) + "\n")
    return folder


def test_the_cli_prints_the_verdict_and_refuses_a_candidate_study_of_another_policy(tmp_path):
    policy = "some/policy.pt"
    pid = _study(tmp_path / "pid", "pid", 2)
    shipped = _study(tmp_path / "shipped", "ppo", 2)
    candidate = _study(tmp_path / "cand", "ppo", 10, {"ppo": {"policy": policy}})
    args = ["--pid", str(pid), "--incumbent", str(shipped), "--candidate", str(candidate), "--episodes", "10"]
    script = ROOT / "studies" / "reconfirm_ppo.py"
    out, wrong, bad = run_many([(script, [*args, "--policy", policy, "--table", str(tmp_path / "verdict.md")], ROOT),
                                (script, [*args, "--policy", "another/policy.pt"], ROOT),
                                (script, [*args[:-1], "0", "--policy", policy], ROOT)])
    assert out.returncode == 0, out.stderr
    assert "8 / 0 (exact McNemar p = 0.0078)" in out.stdout and "replaces the shipped policy." in out.stdout
    assert (tmp_path / "verdict.md").read_text() == out.stdout
    assert wrong.returncode == 2 and wrong.stderr.count("\n") == 1 and "another/policy.pt" in wrong.stderr
    assert bad.returncode == 2
    assert bad.stderr.strip() == "reconfirm_ppo.py: error: --episodes 0 is invalid: allowed >= 1"


def test_the_committed_second_look_at_ftdw12_seed_1_reproduces_its_verdict():
    """The three committed studies of the fresh episodes, judged again: the table in docs is what the
    rule gives, and the candidate flown is the confirmation's seed-1 checkpoint (the same tensors)."""
    from studies.training.recipe_choice import study_rows
    from studies.training.reconfirmation import verdict_table

    folder, policy = ROOT / "docs/results/ppo/reconfirm_ftdw12", "docs/results/ppo/ftdw12/s1/policy.pt"
    seeds = reconfirmation_seeds()
    pid = Flown.from_rows("pid", study_rows(folder / "pid", "pid", seeds, None, "yolo_kcf"))
    shipped = Flown.from_rows("shipped", study_rows(folder / "shipped", "ppo", seeds, None, "yolo_kcf"))
    candidate = Flown.from_rows(policy, study_rows(folder / "ftdw12_s1", "ppo", seeds, {"ppo": {"policy": policy}},
                                                   "yolo_kcf"))
    text = verdict_table(pid, shipped, candidate, reconfirmed(pid, shipped, candidate))
    assert (ROOT / "docs/ppo_reconfirm_kept_verdict.md").read_text() == text
    assert same_tensors(ROOT / policy, ROOT / "docs/results/ppo/confirm_ftdw12/ppo_ftdw12_s1_30000/policy.pt")
