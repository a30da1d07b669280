"""An experiment file's fields are checked where the file is read: a bad seed range, selection rule,
bar or recorded choice names the file, the key and what is allowed, before any reader (the report's
bar tables, the ship path) indexes into it."""

from pathlib import Path

import pytest
import yaml

from studies import ship_policy
from studies.harness.cli import run_cli
from studies.reporting.experiment_fields import ExperimentFileError, seed_range
from studies.reporting.experiments import of_kind, read_experiment

SHA = "e" * 64


def _doc(**changes):
    doc = {"name": "tiny", "kind": "ppo_recipe", "purpose": "a test", "command": "none", "overrides": {},
           "seeds": {"training": [0, 1], "selection": [10000, 10019],
                     "evaluation": {"case_study": [0, 24], "sequences": "data/detector/eval"}},
           "selection_rule": "kept up to 0.6", "selection": {"bar": 0.6, "max_steps": 30},
           "result": {"headline": "not evaluated yet"}, "regenerate": {}}
    doc.update(changes)
    return doc


def _write(root: Path, doc: dict) -> Path:
    path = root / "results" / "experiments" / f"{doc['name']}.yaml"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(yaml.safe_dump(doc, sort_keys=False))
    return path


def _bar_doc(**bar_changes):
    bar = {"median_avg_distance_m": {"nominal": 10.0}, "seeds": [0, 24], **bar_changes}
    return _doc(name="bar", kind="shipped_policy_bar", bar=bar,
                heldout_sets=[{"label": "fresh", "seeds": [10300, 10399], "ppo": "a", "pid": "b",
                               "policy_sha256": SHA}])


@pytest.mark.parametrize(("spec", "seeds"), [([3, 5], [3, 4, 5]), ([7], [7]), ([], [])])
def test_a_seed_range_stands_for_its_seeds(spec, seeds):
    assert seed_range(spec) == seeds


@pytest.mark.parametrize("spec", [[5, 3], [1, 2, 3], [-1, 4], [True, 3], ["0", "24"], "0-24", None, [0.5, 2]])
def test_a_bad_seed_range_is_refused_naming_what_is_allowed(spec):
    with pytest.raises(ExperimentFileError, match=r"seeds.selection is .*: allowed \[first, last\] seeds"):
        seed_range(spec, "seeds.selection")


def test_a_valid_file_reads(tmp_path):
    assert read_experiment(_write(tmp_path, _doc()))["seeds"]["selection"] == [10000, 10019]
    assert read_experiment(_write(tmp_path, _bar_doc()))["kind"] == "shipped_policy_bar"


RANGE = "allowed [first, last] seeds with 0 <= first <= last, [seed] or []"
BAD = [  # (changes, what the message says of the value after the file's name, what it allows)
    ({"seeds": {"training": [0], "selection": [10019, 10000], "evaluation": {}}}, "seeds.selection is [10019, 10000]",
     RANGE),
    ({"seeds": {"training": [0], "selection": "10000", "evaluation": {}}}, "seeds.selection is '10000'", RANGE),
    ({"seeds": {"training": ["a"], "selection": [], "evaluation": {}}}, "seeds.training is ['a']",
     "allowed a list of seeds >= 0"),
    ({"seeds": {"training": [], "selection": [], "evaluation": {"case_study": [0, 24, 3]}}},
     "seeds.evaluation.case_study is [0, 24, 3]", RANGE),
    ({"seeds": {"training": [], "selection": [], "evaluation": [0, 24]}}, "seeds.evaluation is [0, 24]",
     "allowed a mapping of set names to seed ranges"),
    ({"selection": {"bar": "high"}}, "selection.bar is 'high'", "allowed a fraction of the episodes in (0, 1]"),
    ({"selection": {"bar": 1.5}}, "selection.bar is 1.5", "allowed a fraction of the episodes in (0, 1]"),
    ({"selection": {"bar": 0.6, "max_steps": 0}}, "selection.max_steps is 0", "allowed a whole number >= 1"),
    ({"selection": [0.6]}, "selection is [0.6]", "allowed a mapping of fields"),
    ({"result": {"headline": "x", "evaluation": {"chosen": {"run": "runs/a", "step": "last"}}}},
     "result.evaluation.chosen is {'run': 'runs/a', 'step': 'last'}", "allowed a run folder (run: PATH) and a step"),
    ({"result": {"headline": "x", "evaluation": ["chosen"]}}, "result.evaluation is ['chosen']", "allowed a mapping"),
    ({"kind": 3}, "kind is 3", "allowed a non-empty string"),
]


def _refused(path: Path, what: str, allowed: str, read=read_experiment) -> None:
    with pytest.raises(ExperimentFileError) as refused:
        read(path)
    message = str(refused.value)
    assert message.startswith(f"{path}: {what}: ") and allowed in message, message


@pytest.mark.parametrize(("changes", "what", "allowed"), BAD, ids=[w.split(" is ")[0] for _, w, _ in BAD])
def test_a_bad_field_names_the_file_the_key_and_what_is_allowed(tmp_path, changes, what, allowed):
    _refused(_write(tmp_path, _doc(**changes)), what, allowed)


LIMITS = "allowed a mapping of distributions (nominal, low_amp, high_amp; nominal among them) to limits in m > 0"
BAD_BARS = [
    ({"seeds": [24, 0]}, "bar.seeds is [24, 0]", RANGE),
    ({"seeds": []}, "bar.seeds is []", "allowed [first, last] seeds or [seed], not none"),
    ({"median_avg_distance_m": {"nominal": "ten"}}, "bar.median_avg_distance_m is {'nominal': 'ten'}", LIMITS),
    ({"median_avg_distance_m": {"nominal": 10.0, "windy": 3.0}},
     "bar.median_avg_distance_m is {'nominal': 10.0, 'windy': 3.0}", LIMITS),
    ({"median_avg_distance_m": {"low_amp": 9.0}}, "bar.median_avg_distance_m is {'low_amp': 9.0}", LIMITS),
]


@pytest.mark.parametrize(("changes", "what", "allowed"), BAD_BARS)
def test_a_bad_bar_is_refused_before_the_report_reads_it(tmp_path, changes, what, allowed):
    path = _write(tmp_path, _bar_doc(**changes))
    _refused(path, what, allowed, read=lambda _: of_kind(tmp_path, "shipped_policy_bar"))


@pytest.mark.parametrize(("heldout", "what", "allowed"), [
    ({"label": "x", "seeds": [1, 2], "ppo": "a", "pid": "b"},
     "heldout_sets[0] is {'label': 'x', 'seeds': [1, 2], 'ppo': 'a', 'pid': 'b'}",
     "allowed a mapping with label, seeds, ppo, pid, policy_sha256"),
    ({"label": "x", "seeds": [2, 1], "ppo": "a", "pid": "b", "policy_sha256": SHA}, "heldout_sets[0].seeds is [2, 1]",
     RANGE),
    ({"label": "x", "seeds": [1, 2], "ppo": "a", "pid": "b", "policy_sha256": "e00f"},
     "heldout_sets[0].policy_sha256 is 'e00f'", "allowed 64 lowercase hex digits"),
    ({"label": "x", "seeds": [1, 2], "ppo": 5, "pid": "b", "policy_sha256": SHA}, "heldout_sets[0].ppo is 5",
     "allowed a non-empty string"),
])
def test_a_bad_heldout_set_is_refused(tmp_path, heldout, what, allowed):
    doc = _bar_doc()
    doc["heldout_sets"] = [heldout]
    _refused(_write(tmp_path, doc), what, allowed)


def test_a_bar_file_without_its_bar_is_refused(tmp_path):
    doc = _bar_doc()
    del doc["bar"]
    with pytest.raises(ExperimentFileError, match="of kind shipped_policy_bar lacks bar"):
        read_experiment(_write(tmp_path, doc))


def test_ship_refuses_a_bad_chosen_checkpoint_in_one_line(tmp_path, capsys):
    _write(tmp_path, _doc(result={"headline": "x", "evaluation": {"chosen": {"run": ["a"], "step": 3}}}))
    with pytest.raises(SystemExit) as stop:
        run_cli("ship_policy.py", lambda: ship_policy.main(["tiny", "--dest", str(tmp_path / "p.pt"),
                                                            "--root", str(tmp_path)]))
    err = capsys.readouterr().err
    assert stop.value.code == 2 and err.count("\n") == 1, err
    assert "tiny.yaml: result.evaluation.chosen is {'run': ['a'], 'step': 3}: allowed a run folder" in err
