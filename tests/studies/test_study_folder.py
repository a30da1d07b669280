"""Study folders read back and merged: the summary is a function of the episodes alone."""

import json
import shutil
from pathlib import Path

import pytest
import yaml
from cli_scripts import ROOT, script
from forked_cli import run_many

from controllers.typed_config import ConfigError
from studies.harness.results import episodes_csv, read_episodes, summarize
from studies.harness.study_folder import drop, load_study, merge

# a committed 30-episode study of three controllers (pid, ekf_ibvs, mpc; 10 seeds each)
STUDY = ROOT / "results/latency/nominal/projected__none"


def _split(tmp_path: Path, name: str, controllers: list[str]) -> Path:
    """A copy of STUDY holding only ``controllers``, as if they had been flown on their own."""
    out = tmp_path / name
    out.mkdir()
    config = yaml.safe_load((STUDY / "config.yaml").read_text())
    config["study"]["controllers"] = controllers
    config["controllers"] = {c: v for c, v in config["controllers"].items() if c in controllers}
    (out / "config.yaml").write_text(yaml.safe_dump(config, sort_keys=False))
    rows = [r for r in read_episodes(STUDY / "episodes.csv") if r.controller in controllers]
    (out / "episodes.csv").write_text(episodes_csv(rows))
    return out


def test_episodes_csv_reads_back_to_the_byte():
    assert episodes_csv(read_episodes(STUDY / "episodes.csv")) == (STUDY / "episodes.csv").read_text()


def test_a_study_split_and_merged_summarizes_as_the_whole(tmp_path):
    a, b = _split(tmp_path, "a", ["pid"]), _split(tmp_path, "b", ["ekf_ibvs", "mpc"])
    config, episodes = merge([(p, *load_study(p)) for p in (a, b)])
    whole_config, whole = load_study(STUDY)
    assert config["study"]["controllers"] == whole_config["study"]["controllers"]
    assert [(r.controller, r.seed) for r in episodes] == [(r.controller, r.seed) for r in whole]
    assert summarize(episodes, config["study"]["controllers"], 600) == json.loads(
        (STUDY / "summary.json").read_text())
    assert [s["controllers"] for s in config["merged"]] == [["pid"], ["ekf_ibvs", "mpc"]]


def test_a_controller_dropped_and_merged_again_gives_the_whole_back(tmp_path):
    """Replacing a controller's episodes (a retrained policy flown again): drop it, merge the new run."""
    config, episodes = load_study(STUDY)
    without, rest = drop(config, episodes, ["mpc"], STUDY)
    assert without["study"]["controllers"] == ["pid", "ekf_ibvs"] and "mpc" not in without["controllers"]
    assert {r.controller for r in rest} == {"pid", "ekf_ibvs"} and len(rest) == 2 * len(episodes) // 3
    again, merged = merge([(STUDY, without, rest), (tmp_path, *load_study(_split(tmp_path, "m", ["mpc"])))])
    assert again["study"]["controllers"] == config["study"]["controllers"]
    assert summarize(merged, again["study"]["controllers"], 600) == json.loads((STUDY / "summary.json").read_text())
    with pytest.raises(ConfigError, match="--drop ppo: .* has no controller 'ppo'"):
        drop(config, episodes, ["ppo"], STUDY)


def test_merging_other_episodes_or_the_same_controller_twice_is_refused(tmp_path):
    a, b = _split(tmp_path, "a", ["pid"]), _split(tmp_path, "b", ["pid", "mpc"])
    with pytest.raises(ConfigError, match="both hold controller 'pid'"):
        merge([(p, *load_study(p)) for p in (a, b)])
    c = _split(tmp_path, "c", ["mpc"])
    config = yaml.safe_load((c / "config.yaml").read_text())
    config["env"]["scenario"]["altitude"] = 60.0
    (c / "config.yaml").write_text(yaml.safe_dump(config))
    with pytest.raises(ConfigError, match="env.scenario.altitude is 60.0 there, 50.0 here"):
        merge([(p, *load_study(p)) for p in (a, c)])
    d = _split(tmp_path, "d", ["mpc"])
    config = yaml.safe_load((d / "config.yaml").read_text())
    config["study"]["hardware"] = "rpi5"
    (d / "config.yaml").write_text(yaml.safe_dump(config))
    with pytest.raises(ConfigError, match="study.hardware is 'rpi5' there, 'none' here"):
        merge([(p, *load_study(p)) for p in (a, d)])


def test_a_study_recorded_before_user_metrics_existed_merges_with_one_without_any(tmp_path):
    """A record without ``metrics`` flew no user metric, as a newer one recording ``[]`` did; one that
    flew a user metric still differs."""
    a, b = _split(tmp_path, "a", ["pid"]), _split(tmp_path, "b", ["mpc"])
    for folder, metrics in ((a, None), (b, [])):
        config = yaml.safe_load((folder / "config.yaml").read_text())
        config["study"].pop("metrics", None)
        if metrics is not None:
            config["study"]["metrics"] = metrics
        (folder / "config.yaml").write_text(yaml.safe_dump(config))
    config, _ = merge([(p, *load_study(p)) for p in (a, b)])
    assert config["study"]["controllers"] == ["pid", "mpc"]
    config = yaml.safe_load((b / "config.yaml").read_text())
    config["study"]["metrics"] = ["my_metrics:jerk"]
    (b / "config.yaml").write_text(yaml.safe_dump(config))
    with pytest.raises(ConfigError, match="study.metrics"):
        merge([(p, *load_study(p)) for p in (a, b)])


def test_summarize_study_rewrites_a_folder_and_refuses_a_non_study(tmp_path):
    folder = tmp_path / "s"
    shutil.copytree(STUDY, folder)
    (folder / "summary.json").write_text("{}")
    rewrite, not_a_study, no_ppo = run_many([  # in this order: the refusal comes after the rewrite
        (script("summarize_study.py"), [str(folder), "--no-plots"], tmp_path),
        (script("summarize_study.py"), [str(tmp_path / "nothing")], tmp_path),
        (script("summarize_study.py"), [str(folder), "--drop", "ppo", "--no-plots"], tmp_path)])
    assert rewrite.returncode == 0, rewrite.stderr
    assert not_a_study.returncode == 2 and not_a_study.stderr.count("\n") == 1
    assert "is not a study folder: config.yaml is missing" in not_a_study.stderr
    assert no_ppo.returncode == 2 and no_ppo.stderr.count("\n") == 1 and "has no controller 'ppo'" in no_ppo.stderr
    # rewritten by the first call, and the refusal wrote nothing
    assert (folder / "summary.json").read_text() == (STUDY / "summary.json").read_text()
