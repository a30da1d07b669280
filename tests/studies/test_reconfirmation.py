"""The second look at one PPO candidate on fresh episodes: the rule's three tests, its CLI, and the
ship it licenses."""

import dataclasses
import io
import json
import shutil
import zipfile
from pathlib import Path

import pytest
from forked_cli import run_many

from controllers.atomic_files import dump_yaml
from controllers.policy_file import same_tensors
from studies.harness.content_hash import sha256_file
from studies.training.ppo_confirmation import confirmation_seeds
from studies.training.ppo_selection import selection_seeds
from studies.training.reconfirmation import Flown, reconfirmation_seeds, reconfirmed

ROOT = Path(__file__).resolve().parents[2]
CARD = ROOT / "controllers" / "data" / "ppo_policy.json"
CANDIDATE = ROOT / "docs" / "results" / "ppo" / "ftdw12" / "s1" / "policy.pt"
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
    out, wrong, bad, no_run = run_many([
        (script, [*args, "--policy", policy, "--table", str(tmp_path / "verdict.md")], ROOT),
        (script, [*args, "--policy", "another/policy.pt"], ROOT),
        (script, [*args[:-1], "0", "--policy", policy], ROOT),
        (script, [*args, "--policy", policy, "--ship", str(tmp_path)], ROOT)])
    assert out.returncode == 0, out.stderr
    assert "8 / 0 (exact McNemar p = 0.0078)" in out.stdout and "replaces the shipped policy." in out.stdout
    assert (tmp_path / "verdict.md").read_text() == out.stdout
    assert wrong.returncode == 2 and wrong.stderr.count("\n") == 1 and "another/policy.pt" in wrong.stderr
    assert bad.returncode == 2
    assert bad.stderr.strip() == "reconfirm_ppo.py: error: --episodes 0 is invalid: allowed >= 1"
    assert no_run.returncode == 2 and no_run.stderr.count("\n") == 1 and "--ship needs --run" in no_run.stderr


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
    verdict = reconfirmed(pid, shipped, candidate)
    assert (ROOT / "docs/ppo_reconfirm_kept_verdict.md").read_text() == verdict_table(pid, shipped, candidate, verdict)
    assert same_tensors(ROOT / policy, ROOT / "docs/results/ppo/confirm_ftdw12/ppo_ftdw12_s1_30000/policy.pt")
    # and the swap it licensed: the shipped weights are the candidate's, the card records this verdict,
    # the replaced file is the one the incumbent's study flew, and the start is the run's --init
    training = json.loads(CARD.read_text())["training"]
    assert same_tensors(CARD.with_suffix(".pt"), ROOT / policy)
    record = training["reconfirmation"]
    assert record["verdict"] == dataclasses.asdict(verdict) and record["run"] == "ppo_ftdw12_s1"
    assert (record["candidate"]["kept"], record["incumbent"]["kept"], record["pid"]["kept"]) == (78, 68, 64)
    flown_files = json.loads((folder / "shipped" / "study.json").read_text())["files"]
    assert training["replaces"]["sha256"] in {sha for f, sha in flown_files.items() if f.endswith("ppo_policy.pt")}
    assert training["start"]["policy"] == training["setup"]["init"] == "docs/results/ppo/dw6yaw/s0/policy.pt"
    assert training["start"]["sha256"] == sha256_file(ROOT / training["start"]["policy"])


def test_the_committed_second_look_at_ftlr_seed_0_keeps_the_shipped_policy():
    """The same rule on the same fresh episodes for the next candidate: the PID's study is the first
    look's, the incumbent's is the shipped policy flown on its defaults (equal to the first look's
    ``ftdw12_s1`` study, the same tensors by another path, but for act()), and the verdict in docs
    is what the rule gives: 6 / 3 discordant is no resolved gain, so nothing ships."""
    from studies.training.recipe_choice import study_rows
    from studies.training.reconfirmation import verdict_table

    first, folder = ROOT / "docs/results/ppo/reconfirm_ftdw12", ROOT / "docs/results/ppo/reconfirm_ftlr"
    policy = "docs/results/ppo/ftlr/s0/policy.pt"
    seeds = reconfirmation_seeds()
    pid = Flown.from_rows("pid", study_rows(first / "pid", "pid", seeds, None, "yolo_kcf"))
    shipped_rows = study_rows(folder / "shipped", "ppo", seeds, None, "yolo_kcf")
    shipped = Flown.from_rows("shipped", shipped_rows)
    candidate = Flown.from_rows(policy, study_rows(folder / "ftlr_s0", "ppo", seeds, {"ppo": {"policy": policy}},
                                                   "yolo_kcf"))
    verdict = reconfirmed(pid, shipped, candidate)
    assert not verdict.replaces
    assert (ROOT / "docs/ppo_reconfirm_ftlr_verdict.md").read_text() == verdict_table(pid, shipped, candidate, verdict)
    assert same_tensors(ROOT / policy, ROOT / "docs/results/ppo/confirm_ftlr/ppo_ftlr_s0_120000/policy.pt")
    flown_files = json.loads((folder / "shipped" / "study.json").read_text())["files"]
    flown = {sha for f, sha in flown_files.items() if f.endswith("ppo_policy.pt")}
    assert sha256_file(CARD.with_suffix(".pt")) in flown  # the incumbent flew the shipped file itself


def _fingerprint(study: Path, policy: Path) -> Path:
    """The ``study.json`` a study that flew ``policy`` writes (only its files matter here)."""
    (study / "study.json").write_text(json.dumps({"files": {str(policy.resolve()): sha256_file(policy)}}))
    return study


def _run_of(policy: Path, folder: Path) -> Path:
    """A training run folder whose checkpoint at the candidate card's selected step holds ``policy``'s
    tensors."""
    import torch

    from studies.training.ppo_setup import checkpoint_path

    source = CANDIDATE.parent
    folder.mkdir()
    for name in ("setup.yaml", "evaluations.csv", "segments.json"):
        shutil.copy(source / name, folder / name)
    shutil.copy(CARD.parent / "ppo_training" / "episodes.csv", folder / "episodes.csv")
    step = json.loads(CANDIDATE.with_suffix(".json").read_text())["training"]["selection"]["selected"]["timesteps"]
    checkpoint = checkpoint_path(folder, step)
    checkpoint.parent.mkdir()
    buffer = io.BytesIO()
    torch.save(torch.load(policy, weights_only=True), buffer)
    with zipfile.ZipFile(checkpoint, "w") as z:
        z.writestr("policy.pth", buffer.getvalue())
    return folder


def test_a_ship_needs_the_rules_yes_and_the_incumbents_own_file_and_keeps_what_it_replaced(tmp_path):
    """``--ship``: refused for a verdict that keeps the incumbent, for a destination other than the file
    the incumbent's study flew, and for a run that did not make the candidate; otherwise the candidate's
    tensors ship, with the verdict, the replaced card, the start's card and the recipe choice."""
    from controllers.typed_config import ConfigError
    from studies.reconfirm_ppo import ship

    replaced = ROOT / "docs" / "results" / "ppo" / "confirm_ftdw12" / "shipped_start" / "policy.pt"
    dest = tmp_path / "data"
    dest.mkdir()
    shutil.copy(replaced, dest / "ppo_policy.pt")
    shutil.copy(replaced.with_suffix(".json"), dest / "ppo_policy.json")
    before = json.loads((dest / "ppo_policy.json").read_text())["training"]
    run = _run_of(CANDIDATE, tmp_path / "ppo_ftdw12_s1")
    studies = {"pid": _study(tmp_path / "pid", "pid", 2),
               "incumbent": _fingerprint(_study(tmp_path / "shipped", "ppo", 2), dest / "ppo_policy.pt"),
               "candidate": _fingerprint(_study(tmp_path / "cand", "ppo", 10), CANDIDATE)}
    pid, shipped = flown("pid", 2), flown("shipped", 2)
    yes, no = reconfirmed(pid, shipped, flown("c", 10)), reconfirmed(pid, shipped, flown("c", 5))
    runs = {"pid": pid, "incumbent": shipped, "candidate": flown("c", 10)}
    with pytest.raises(ConfigError, match="does not replace the shipped policy"):
        ship(dest, CANDIDATE, run, runs, studies, no, "yolo_kcf")
    with pytest.raises(ConfigError, match="did not fly"):
        ship(dest, CANDIDATE, run, runs, {**studies, "incumbent": studies["candidate"]}, yes, "yolo_kcf")
    other = _run_of(replaced, tmp_path / "other")  # its checkpoint holds the incumbent's tensors
    with pytest.raises(ConfigError, match="its checkpoint at 30000 steps is not"):
        ship(dest, CANDIDATE, other, runs, studies, yes, "yolo_kcf")
    assert same_tensors(dest / "ppo_policy.pt", replaced)  # nothing was written by the refusals
    ship(dest, CANDIDATE, run, runs, studies, yes, "yolo_kcf")
    assert same_tensors(dest / "ppo_policy.pt", CANDIDATE)
    training = json.loads((dest / "ppo_policy.json").read_text())["training"]
    assert training["reconfirmation"]["verdict"] == dataclasses.asdict(yes)
    assert training["reconfirmation"]["candidate"] == {"name": "c", "kept": 10, "episodes": 10,
                                                      "median_distance": 9.0}
    assert training["replaces"] == {"policy": str(dest / "ppo_policy.pt"), "sha256": sha256_file(replaced),
                                    **{k: v for k, v in before.items() if k != "recipe_choice"}}
    assert training["start"]["policy"] == "docs/results/ppo/dw6yaw/s0/policy.pt"
    assert training["recipe_choice"] == before.get("recipe_choice")
    assert (dest / "ppo_training" / "evaluations.csv").read_text() == (run / "evaluations.csv").read_text()
    with pytest.raises(ConfigError, match="did not fly"):  # the incumbent's study flew the file now replaced
        ship(dest, CANDIDATE, run, runs, studies, yes, "yolo_kcf")
