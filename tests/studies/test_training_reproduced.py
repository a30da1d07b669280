"""The shipped policy's lineage, trained again on the machine that trained it, is the same lineage:
the committed reruns (``docs/results/ppo/repro/``) hold the originals' tensors and evaluations.

These read committed files only. The reruns ran the commands their cards record, which differ from
the originals' only in ``--out``; a rerun that drifted by one bit would fail here."""

import json
from pathlib import Path

import pytest

from controllers.policy_file import same_tensors
from controllers.ppo import SHIPPED_POLICY

ROOT = Path(__file__).resolve().parents[2]
RESULTS = ROOT / "docs/results/ppo"
RERUNS = {  # rerun folder -> the original run's committed folder
    "dw6yaw_s0": RESULTS / "dw6yaw/s0",  # from a fresh network: the shipped policy's start
    "ftdw12_s1": RESULTS / "ftdw12/s1",  # from that start's tensors: the shipped policy
}


@pytest.mark.parametrize("name", RERUNS)
def test_a_rerun_trains_the_same_policy_and_evaluates_it_the_same(name):
    rerun, original = RESULTS / "repro" / name, RERUNS[name]
    assert same_tensors(rerun / "policy.pt", original / "policy.pt")
    assert (rerun / "evaluations.csv").read_text() == (original / "evaluations.csv").read_text()
    ours, theirs = (json.loads((d / "policy.json").read_text())["training"] for d in (rerun, original))
    assert ours["setup"] == theirs["setup"] and ours["seed"] == theirs["seed"]
    assert ours["command"].replace(f"runs/repro_{name}", "OUT") == theirs["command"].replace(f"runs/ppo_{name}", "OUT")
    assert ours["selection"]["selected"] == theirs["selection"]["selected"]


def test_the_rerun_lineage_ends_in_the_shipped_weights():
    assert same_tensors(RESULTS / "repro/ftdw12_s1/policy.pt", SHIPPED_POLICY)
    start = json.loads((RESULTS / "repro/ftdw12_s1/policy.json").read_text())["training"]["setup"]["init"]
    assert same_tensors(ROOT / start, RESULTS / "repro/dw6yaw_s0/policy.pt")
