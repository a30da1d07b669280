"""The bar's nominal half on the 100-episode held-out sets: numbers from the committed studies, and a
table that refuses a study of another policy instead of quoting it as the shipped one's."""

import json
import shutil

import pytest
import yaml
from cli_scripts import ROOT

from studies.reporting.bar_heldout import HeldOutSet, heldout_bar_table
from studies.reporting.sections import BAR_HELDOUT
from studies.reporting.sources import SourceError
from studies.training.ppo_confirmation import confirmation_seeds

SHIPPED = ROOT / "controllers/data/ppo_policy.pt"
CONFIRMATION = BAR_HELDOUT["confirmation (took part in choosing it)"]


def _rows(sets: dict[str, HeldOutSet]) -> list[list[str]]:
    lines = heldout_bar_table(ROOT, SHIPPED, sets).splitlines()[2:]
    return [[c.strip() for c in line.strip("|").split("|")] for line in lines]


def test_the_confirmation_row_counts_the_committed_episodes():
    """80 of 100 kept against the PID's 49 is the confirmation's own count (docs/ppo_finetune_d6_confirmation.md);
    36 / 5 discordant are the paired outcomes; 9.85 m is the policy's median over the 100 episodes."""
    [row] = _rows({"c": HeldOutSet(ROOT / CONFIRMATION.ppo, ROOT / CONFIRMATION.pid, CONFIRMATION.seeds)})
    assert row[:5] == ["c", "10100-10199", "80/100 (0.71-0.87)", "49/100 (0.39-0.59)", "36 / 5 (<0.001)"]
    assert row[5].startswith("9.85 m (") and row[6] == "yes"


def test_the_fresh_row_pairs_the_policy_with_the_pid_of_the_same_study():
    """Both controllers flew 10300-10399 in one study: 81 against 70 kept, 20 / 9 discordant (the
    study's own paired table, before Holm: 0.061), a median of 8.83 m, inside the 10 m cap."""
    fresh = next(h for label, h in BAR_HELDOUT.items() if label.startswith("fresh"))
    [row] = _rows({"f": HeldOutSet(ROOT / fresh.ppo, ROOT / fresh.pid, fresh.seeds)})
    assert row[1:5] == ["10300-10399", "81/100 (0.72-0.87)", "70/100 (0.60-0.78)", "20 / 9 (0.061)"]
    assert row[5].startswith("8.83 m (") and row[6] == "yes"


def test_a_study_of_another_policy_is_refused(tmp_path):
    """A study folder whose policy file is not the shipped policy's tensors (here a probe checkpoint)
    must not be quoted as the shipped policy's."""
    study = tmp_path / "study"
    shutil.copytree(ROOT / CONFIRMATION.ppo, study)
    config = yaml.safe_load((study / "config.yaml").read_text())
    config["study"]["controller_config"]["ppo"]["policy"] = "docs/results/ppo/ftd6/probe/s0_60000.pt"
    (study / "config.yaml").write_text(yaml.safe_dump(config))
    with pytest.raises(SourceError, match="did not fly the shipped policy"):
        heldout_bar_table(ROOT, SHIPPED, {"x": HeldOutSet(study, ROOT / CONFIRMATION.pid, confirmation_seeds())})


def test_a_default_policy_study_of_another_file_is_refused(tmp_path):
    """A study flown on the default policy proves which file that was by the hash its study.json
    recorded; a hash of another file (the policy shipped before) is refused."""
    fresh = next(h for label, h in BAR_HELDOUT.items() if label.startswith("fresh"))
    study = tmp_path / "study"
    shutil.copytree(ROOT / fresh.ppo, study)
    info = json.loads((study / "study.json").read_text())
    shipped_key = next(k for k in info["files"] if k.endswith("controllers/data/ppo_policy.pt"))
    info["files"][shipped_key] = "0" * 64
    (study / "study.json").write_text(json.dumps(info))
    with pytest.raises(SourceError, match="did not fly the shipped policy"):
        heldout_bar_table(ROOT, SHIPPED, {"x": HeldOutSet(study, study, fresh.seeds)})


def test_a_summary_of_other_episodes_is_refused(tmp_path):
    study = tmp_path / "study"
    shutil.copytree(ROOT / CONFIRMATION.ppo, study)
    summary = json.loads((study / "summary.json").read_text())
    summary["controllers"]["ppo"]["metrics"]["avg_distance"]["median"] += 0.5
    (study / "summary.json").write_text(json.dumps(summary))
    with pytest.raises(SourceError, match="summary.json is not of its episodes.csv"):
        heldout_bar_table(ROOT, SHIPPED, {"x": HeldOutSet(study, ROOT / CONFIRMATION.pid, confirmation_seeds())})
