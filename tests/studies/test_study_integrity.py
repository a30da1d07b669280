"""A study folder holds one study: locked while it runs, fingerprinted by the content of every file
its results depend on, and never adopted from an orphan or corrupt journal."""

import hashlib
import json
import os
import shutil
import stat
import subprocess
from pathlib import Path

import pytest
from cli_scripts import command

from controllers.pid import PidConfig
from controllers.ppo import SHIPPED_POLICY
from controllers.typed_config import ConfigError, merge
from studies import StudySpec, run_study
from studies.harness.folder_lock import FolderInUseError
from studies.harness.journal import Journal
from studies.harness.provenance import DependencyChangedError, code_version, source_files
from studies.harness.rollout import run_episode
from studies.harness.run import controller_configs, tasks

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]
TINY = dict(controllers=("pid",), episodes=1, max_steps=5, workers=1)


def _cli(out: Path) -> list[str]:
    # SlowHover (20 ms an act) makes each study last seconds, so the two surely overlap
    return [*command("case_study.py"), "--controllers", "pid,sample_controllers:SlowHover", "--episodes", "3",
            "--max-steps", "60", "--perception", "projected", "--workers", "1", "--out", str(out), "--quiet",
            "--no-plots"]


def test_two_studies_started_together_into_one_folder_cannot_both_run(tmp_path):
    out = tmp_path / "out"
    env = {**os.environ, "PYTHONPATH": str(HERE)}
    procs = [subprocess.Popen(_cli(out), env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
             for _ in range(2)]
    results = [(p.wait(timeout=300), p.stderr.read()) for p in procs]
    codes = sorted(code for code, _ in results)
    assert codes == [0, 2], results
    refused = next(err for code, err in results if code == 2)
    assert "is in use by another study (pid" in refused and refused.count("\n") == 1
    lines = (out / "episodes.jsonl").read_text().splitlines()
    assert len(lines) == 6  # 3 episodes x 2 controllers, each recorded once


def test_a_held_folder_refuses_a_second_study_before_it_writes(tmp_path):
    with Journal(tmp_path, {"a": 1}) as holder:
        holder.open()
        with pytest.raises(FolderInUseError, match=f"pid {os.getpid()}"):
            run_study(StudySpec(**TINY), tmp_path, progress=False)
        assert not (tmp_path / "episodes.csv").exists()
    run_study(StudySpec(**TINY), tmp_path / "after", progress=False)  # released: usable again


def test_an_orphan_journal_is_not_adopted(tmp_path):
    run_study(StudySpec(**TINY), tmp_path, progress=False)
    (tmp_path / "study.json").unlink()
    with pytest.raises(ConfigError, match="episodes.jsonl without study.json"):
        run_study(StudySpec(**TINY), tmp_path, progress=False)


@pytest.mark.parametrize("metrics", ["missing", None, "text"])
def test_a_journal_line_with_bad_metrics_is_one_clear_error(tmp_path, metrics):
    run_study(StudySpec(**TINY), tmp_path, progress=False)
    row = json.loads((tmp_path / "episodes.jsonl").read_text())
    if metrics == "missing":
        row.pop("metrics")
    else:
        row["metrics"] = metrics
    (tmp_path / "episodes.jsonl").write_text(json.dumps(row) + "\n")
    with pytest.raises(ConfigError, match="episodes.jsonl line 1 is corrupt"):
        run_study(StudySpec(**TINY), tmp_path, progress=False)


def _policy_copy(folder: Path, source: Path = SHIPPED_POLICY) -> Path:
    folder.mkdir(parents=True, exist_ok=True)
    dest = folder / "policy.pt"
    shutil.copy(source, dest)
    shutil.copy(source.with_suffix(".json"), dest.with_suffix(".json"))
    return dest


def _other_policy(folder: Path) -> Path:
    """Another policy of the shipped network's shape (its output layer nudged), with its own card."""
    import dataclasses

    import torch

    from controllers.policy_file import read_state_dict, write_state_dict
    from controllers.ppo import load_card
    from studies.training.policy_export import export_policy

    state = read_state_dict(SHIPPED_POLICY)
    state["action_net.bias"] = state["action_net.bias"] + torch.linspace(0.0, 0.1, state["action_net.bias"].numel())
    folder.mkdir(parents=True, exist_ok=True)
    write_state_dict(state, folder / "weights.pt")
    card = dataclasses.replace(load_card(SHIPPED_POLICY), weights_sha256=None)  # the card describes new weights
    return export_policy(folder / "weights.pt", folder / "policy.pt", card)


def _ppo_spec(policy: Path) -> StudySpec:
    return StudySpec(controllers=("ppo",), episodes=2, max_steps=5, workers=1,
                     controller_config={"ppo": {"policy": str(policy)}})


def test_a_policy_changed_between_runs_is_not_resumed_into_the_old_results(tmp_path):
    policy = _policy_copy(tmp_path / "p")
    run_study(_ppo_spec(policy), tmp_path / "out", progress=False)
    fingerprint = json.loads((tmp_path / "out" / "study.json").read_text())
    assert fingerprint["files"] and fingerprint["code"]["sources_sha256"] == code_version()["sources_sha256"]
    _policy_copy(tmp_path / "p", _other_policy(tmp_path / "other"))  # same path
    with pytest.raises(ConfigError, match=r"different study \(files\."):
        run_study(_ppo_spec(policy), tmp_path / "out", progress=False)


def test_a_policy_swapped_during_a_study_stops_it(tmp_path):
    policy = _policy_copy(tmp_path / "p")
    spec = _ppo_spec(policy)
    first, second = tasks(spec, controller_configs(spec)["files"])
    run_episode(first)
    _policy_copy(tmp_path / "p", _other_policy(tmp_path / "other"))
    with pytest.raises(DependencyChangedError, match=r"p/policy\.(pt|json) changed since the study started"):
        run_episode(second)


def test_result_files_follow_the_umask(tmp_path):
    previous = os.umask(0o022)
    try:
        run_study(StudySpec(**TINY), tmp_path, progress=False)
    finally:
        os.umask(previous)
    for name in ("episodes.csv", "summary.json", "config.yaml", "study.json", "episodes.jsonl"):
        assert stat.S_IMODE((tmp_path / name).stat().st_mode) == 0o644, name


def test_a_number_in_exponent_notation_is_a_number():
    """PyYAML (YAML 1.1) reads ``1e-3`` as a string; a float field takes it as 0.001."""
    from controllers.typed_config import parse_overrides

    value = parse_overrides(["pid.k_psi=1e-3"])["pid"]["k_psi"]
    assert merge(PidConfig(), {"k_psi": value}, "pid").k_psi == 0.001
    with pytest.raises(ConfigError, match="expected a number"):
        merge(PidConfig(), {"k_psi": "fast"}, "pid")


def test_the_code_fingerprint_covers_every_package_source():
    """It once hashed an empty list (the packages were looked for one folder too deep), so every
    study recorded sha256 of nothing and a code change went unnoticed."""
    names = {p.relative_to(ROOT).as_posix() for p in source_files()}
    assert {"controllers/ppo.py", "perception/kcf.py", "sim/env.py", "studies/harness/provenance.py",
            "controllers/data/ppo_policy.pt"} <= names
    assert code_version()["sources_sha256"] != hashlib.sha256().hexdigest()
