"""The confirmation: the best checkpoints re-flown on 100 fresh held-out episodes, never on the case studies."""

import csv
import json
import shutil
from pathlib import Path

import pytest

from controllers.policy_file import same_tensors
from controllers.typed_config import ConfigError
from studies.training.ppo_confirmation import (
    CONFIRMATION_TOP,
    Candidate,
    confirmation_seeds,
    confirmed,
    shipped_history,
    start_chain,
    top_checkpoints,
)
from studies.training.ppo_selection import CASE_STUDY_SEEDS, SELECTION_BAR, selection_seeds
from studies.training.recipe_choice import read_baseline

ROOT = Path(__file__).resolve().parents[2]
PID = ROOT / "docs" / "results" / "ppo" / "confirm_pid"
CANDIDATES = ROOT / "docs" / "results" / "ppo" / "confirm"
PID_FULL = ROOT / "docs" / "results" / "ppo" / "confirm_pid_full"
CANDIDATES_FT = ROOT / "docs" / "results" / "ppo" / "confirm_ft"
CANDIDATES_FTYZ = ROOT / "docs" / "results" / "ppo" / "confirm_ftyz"
RESULTS = ROOT / "docs" / "results" / "ppo"
CARD = ROOT / "controllers" / "data" / "ppo_policy.json"
REPLACED = CANDIDATES_FTYZ / "ppo_ftyz_s1_90000" / "policy.pt"  # the policy the second look replaced
SHIPPED = RESULTS / "confirm_ftdw12" / "ppo_ftdw12_s1_30000" / "policy.pt"  # the policy the second look shipped


def row(step: int, kept: int, error: float) -> dict[str, float]:
    return {"timesteps": step, "kept": kept, "episodes": 20, "mean_abs_error": error}


def candidate(seed: int, step: int, kept: int, error: float) -> Candidate:
    return Candidate(f"s{seed}", seed, step, 14, 20, 2.5, kept, 100, error)


def test_the_confirmation_seeds_are_fresh():
    seeds = set(confirmation_seeds())
    assert len(seeds) == 100
    assert not seeds & set(selection_seeds()), "the first ranking's episodes would favour its own winners"
    assert not seeds & set(CASE_STUDY_SEEDS), "the case studies never select anything"


def test_each_run_offers_its_best_checkpoints_by_its_own_selection_rule():
    rows = [row(1, 15, 3.0), row(2, 12, 2.2), row(3, 11, 1.0), row(4, 14, 2.2), row(5, 2, 0.5)]
    # at the 0.6 bar 12-15 of 20 all count as 12: closeness decides (2.2, 2.2 with the earlier first, then 3.0)
    assert [r["timesteps"] for r in top_checkpoints(rows, 0.6, 3)] == [2, 4, 1]
    assert [r["timesteps"] for r in top_checkpoints(rows, 1.0, 2)] == [1, 4]  # most kept first
    with pytest.raises(ValueError, match="--top 0 is invalid"):
        top_checkpoints(rows, 0.6, 0)


def test_the_confirmed_candidate_is_best_by_the_key_with_the_pids_bar():
    found = [candidate(0, 450_000, 60, 3.1), candidate(1, 650_000, 49, 2.6), candidate(2, 600_000, 47, 1.9)]
    # 47/100 is under the PID's 48: more kept wins below the bar, so the closest one (1.9 m) does not ship
    assert confirmed(found, 0.48) == found[1]
    assert confirmed(found, 0.45) == found[2]  # every one clears 45/100: closeness alone
    tie = [candidate(2, 500_000, 50, 2.0), candidate(1, 500_000, 50, 2.0), candidate(1, 400_000, 50, 2.0)]
    assert confirmed(tie, 0.48) == tie[2]  # the earliest step, then the lowest seed
    assert confirmed(tie[:2], 0.48) == tie[1]
    with pytest.raises(ValueError, match="no candidates"):
        confirmed([], 0.48)


def test_the_committed_pid_bar_is_the_pid_on_the_confirmation_episodes():
    pid = read_baseline(PID, "pid", confirmation_seeds())
    # 48 of 100: the committed episodes.csv (projected perception, deterministic), so exact
    assert (pid.kept, pid.episodes) == (48, 100)
    with pytest.raises(ConfigError, match="not a study of the held-out episodes"):
        read_baseline(PID)  # the 20 selection episodes are another study


def test_a_candidate_study_must_have_flown_that_policy(tmp_path):
    study = next(CANDIDATES.glob("*/nominal"))
    policy = str(study.parent.relative_to(ROOT) / "policy.pt")
    assert read_baseline(study, "ppo", confirmation_seeds(), {"ppo": {"policy": policy}}).episodes == 100
    with pytest.raises(ConfigError, match="controller configs"):
        read_baseline(study, "ppo", confirmation_seeds(), {"ppo": {"policy": "another.pt"}})
    copy = tmp_path / "nominal"
    shutil.copytree(study, copy)
    (copy / "episodes.csv").write_text("".join((copy / "episodes.csv").read_text().splitlines(True)[:-1]))
    with pytest.raises(ConfigError, match="no complete 'ppo' rows"):
        read_baseline(copy, "ppo", confirmation_seeds(), {"ppo": {"policy": policy}})


def _judged_again(confirmation: dict, studies: Path, pid: Path, perception: str) -> Candidate:
    """A recorded confirmation judged again from the committed studies: its bar, every candidate's
    score, and the candidate its rule picks."""
    baseline = read_baseline(pid, "pid", confirmation_seeds(), perception=perception)
    assert confirmation["baseline"]["kept"] == baseline.kept
    found = []
    for c in confirmation["candidates"]:
        folder = studies / f"{c['run']}_{c['timesteps']}"
        policy = str(folder.relative_to(ROOT) / "policy.pt")
        score = read_baseline(folder / "nominal", "ppo", confirmation_seeds(), {"ppo": {"policy": policy}}, perception)
        assert (score.kept, score.mean_abs_error) == (c["kept"], pytest.approx(c["mean_abs_error"], abs=1e-9))
        found.append(Candidate(**c))
    best = confirmed(found, baseline.kept / baseline.episodes)
    assert confirmation["chosen"] == {"run": best.run, "timesteps": best.timesteps}
    return best


def test_the_replaced_policy_is_the_end_of_a_chain_of_committed_confirmations():
    """Every confirmation behind the weights the second look replaced, judged again from the committed
    studies: the recipe's (projected, 3 best checkpoints per seed) chose the first fine-tune's start;
    each fine-tune's (full pipeline, each seed's best and the start, flown once) chose the next start,
    and the last one the weights the shipped card replaced, whose copy flew beside every later run."""
    replaced = shipped_history(json.loads(CARD.read_text())["training"])[1]
    chain = start_chain(replaced)  # the recipe's choice first
    recipe = chain[0]["confirmation"]
    chosen = _judged_again(recipe, CANDIDATES, PID, "projected")
    assert len(recipe["candidates"]) == CONFIRMATION_TOP * 3
    chosen_policy = CANDIDATES / f"{chosen.run}_{chosen.timesteps}" / "policy.pt"
    assert [c["confirmation"]["chosen"]["run"].rsplit("_s", 1)[0] for c in chain[1:]] == ["ppo_ft", "ppo_ftyz"]
    for level, (studies, fine_tune) in enumerate(zip((CANDIDATES_FT, CANDIDATES_FTYZ), chain[1:], strict=True)):
        started = ROOT / fine_tune["setup"]["init"]
        assert same_tensors(started, chosen_policy), f"fine-tune {level + 1} did not start from the last choice"
        fine = fine_tune["confirmation"]
        assert fine["perception"] == "yolo_kcf" and fine["with_start"]
        chosen = _judged_again(fine, studies, PID_FULL, "yolo_kcf")
        starts = [c for c in fine["candidates"] if c["timesteps"] == 0]
        assert len(starts) == 1 and len(fine["candidates"]) in (3, 4)  # each seed's best, the start once
        chosen_policy = studies / f"{chosen.run}_{chosen.timesteps}" / "policy.pt"
    assert chosen_policy == REPLACED
    assert same_tensors(RESULTS / "confirm_ftdw12" / "shipped_start" / "policy.pt", REPLACED)


UNSHIPPED = {  # fine-tune: each seed's selected step and its confirmation's kept of 100, in seed order;
    # the policy shipped when it was confirmed, and that policy's kept of the same 100 (full pipeline)
    "ftxy": ([150_000, 30_000, 0], [73, 53, 67], REPLACED, 67),  # seed 2's own choice is the start
    "ftc": ([0, 60_000, 150_000], [67, 68, 72], REPLACED, 67),  # seed 0's own choice is the start
    "ftyaw": ([30_000, 0, 60_000], [54, 42, 57], REPLACED, 67),  # turns at 60 deg/s: seed 1's step 0 is not the start
    "dw6yaw": ([650_000, 650_000, 500_000], [75, 60, 52], REPLACED, 67),  # from scratch: judged against the incumbent
    "ftdw12": ([60_000, 30_000, 241_664], [75, 80, 68], REPLACED, 67),  # begun from dw6yaw s0: against the incumbent
    "ftdw24": ([0, 40_000, 0], [80, 42, 80], SHIPPED, 80),  # the shipped policy's fine-tune: seed 1 under the PID's 49
    "ftlr": ([120_000, 0, 0], [84, 80, 80], SHIPPED, 80),  # at lr 1e-4: seed 0 keeps more, farther on the mean
    "ftd6": ([0, 0, 0], [80, 80, 80], SHIPPED, 80),  # a 6 m training d*: every seed's own choice is the start
}


@pytest.mark.parametrize("name", UNSHIPPED)
def test_the_unshipped_confirmations_keep_the_start(name):
    """The confirmations that shipped nothing, judged again from the committed studies: the
    candidates are each seed's selected checkpoint (its own evaluations) and the start, flown once
    with the same tensors as the policy shipped then and reproducing its own confirmation episodes (a
    run on another action table offers its step 0 as its own, and the start flies apart; runs from
    scratch or from another policy fly beside that policy, ``--incumbent``); the rule's key keeps
    the start, whether a new seed kept more of the 100 episodes or fewer (``ftdw12`` seed 1 shipped
    later, by the second look: ``test_reconfirmation``)."""
    from studies.confirm_ppo import INCUMBENT, on_starts_table
    from studies.training.ppo_confirmation import candidate_name
    from studies.training.ppo_setup import load_setup

    steps, kept, shipped_then, shipped_kept = UNSHIPPED[name]
    bar = read_baseline(PID_FULL, "pid", confirmation_seeds(), perception="yolo_kcf")
    found, own_table = [], set()
    for k in range(3):
        with (RESULTS / name / f"s{k}" / "evaluations.csv").open() as f:
            rows = [{key: float(v) for key, v in r.items()} for r in csv.DictReader(f)]
        best = top_checkpoints(rows, SELECTION_BAR, top=1)[0]
        step = int(best["timesteps"])
        own = on_starts_table(load_setup(RESULTS / name / f"s{k}"))
        own_table.add(own)
        run = f"ppo_{name}_s{0 if step == 0 and own else k}"  # step 0 on the start's table: flown once
        folder = RESULTS / f"confirm_{name}" / candidate_name({"run": run, "timesteps": step})
        score = _confirmation_score(folder)
        found.append(Candidate(f"ppo_{name}_s{k}", k, step, int(best["kept"]), 20, best["mean_abs_error"],
                               score.kept, score.episodes, score.mean_abs_error))
        assert same_tensors(RESULTS / name / f"s{k}" / "policy.pt", folder / "policy.pt")
    assert len(own_table) == 1  # the three seeds fly one table
    init = load_setup(RESULTS / name / "s0").init
    incumbent = not init or not same_tensors(ROOT / init, shipped_then)  # not begun from it
    apart = incumbent or not own_table.pop()
    start = RESULTS / f"confirm_{name}" / candidate_name({"run": INCUMBENT if incumbent else f"ppo_{name}_s0",
                                                         "timesteps": 0, "start": apart})
    if apart:
        score = _confirmation_score(start)
        found.append(Candidate(f"ppo_{name}_s0", 0, 0, 0, 0, 0.0, score.kept, score.episodes, score.mean_abs_error,
                               True))
    assert [c.timesteps for c in found[:3]] == steps and [c.kept for c in found[:3]] == kept
    assert same_tensors(start / "policy.pt", shipped_then)
    assert _confirmation_score(start).kept == shipped_kept and bar.kept == 49
    chosen = confirmed(found, bar.kept / bar.episodes)  # kept decides below the bar, closeness above it
    assert chosen.start if apart else chosen.timesteps == 0
    assert _outcomes(start / "nominal" / "episodes.csv") == _outcomes(shipped_then.parent / "nominal" / "episodes.csv")


def _confirmation_score(folder: Path):
    policy = str(folder.relative_to(ROOT) / "policy.pt")
    return read_baseline(folder / "nominal", "ppo", confirmation_seeds(), {"ppo": {"policy": policy}}, "yolo_kcf")


def _outcomes(episodes: Path) -> list[tuple[str, ...]]:
    """Every column of a study's rows but the wall-clock act() timings."""
    with episodes.open() as f:
        return [tuple(v for k, v in r.items() if not k.startswith("act_")) for r in csv.DictReader(f)]


def _run_folder(folder: Path, rows: list[tuple[int, int, float]], init: str = "",
                perception: str = "projected") -> Path:
    from controllers.atomic_files import dump_yaml
    from controllers.typed_config import to_dict
    from studies.training.ppo_setup import TrainingSetup

    folder.mkdir(parents=True)
    setup = TrainingSetup(perception=perception, init=init, init_sha256="ab" * 32 if init else "")
    dump_yaml(to_dict(setup), folder / "setup.yaml")
    lines = ["timesteps,kept,episodes,mean_abs_error,mean_length,mean_return"]
    lines += [f"{step},{kept},20,{error},1000.0,0.0" for step, kept, error in rows]
    (folder / "evaluations.csv").write_text("\n".join(lines) + "\n")
    return folder


def test_with_start_adds_a_fine_tunes_step_0_once_per_start_file(tmp_path):
    """Runs begun from one --init file share their step 0 (the same tensors): it is flown once, so a
    fine-tune ships only by beating its start on the same episodes."""
    from studies.confirm_ppo import candidate_rows, run_perception

    scores = [(0, 15, 2.6), (30_000, 14, 2.1), (60_000, 9, 1.0)]
    runs = [_run_folder(tmp_path / f"ft_s{k}", scores, init="start.pt", perception="yolo_kcf") for k in (0, 1)]
    starts: set[str] = set()
    assert [r["timesteps"] for r in candidate_rows(runs[0], 1, True, starts)] == [30_000, 0]
    assert [r["timesteps"] for r in candidate_rows(runs[1], 1, True, starts)] == [30_000]  # its start is flown
    assert [r["timesteps"] for r in candidate_rows(runs[1], 3, True, starts)] == [30_000, 60_000]  # not twice
    assert [r["timesteps"] for r in candidate_rows(runs[0], 1, False, set())] == [30_000]
    fresh = _run_folder(tmp_path / "fresh", scores)
    assert [r["timesteps"] for r in candidate_rows(fresh, 1, True, set())] == [30_000]  # no --init: no start
    assert run_perception(runs) == "yolo_kcf"
    with pytest.raises(ConfigError, match="different perceptions"):
        run_perception([*runs, fresh])


def test_a_baseline_must_have_flown_the_runs_perception():
    with pytest.raises(ConfigError, match="'perception': 'projected'"):
        read_baseline(PID, "pid", confirmation_seeds(), perception="yolo_kcf")
