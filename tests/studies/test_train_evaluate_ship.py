"""The one way to ship a policy, end to end at a tiny size: train -> evaluate on the experiment's
seeds by its rule -> ship the choice, with the experiment file recording each step."""

import json
import shutil
from pathlib import Path

import pytest
import yaml

from controllers.policy_file import same_tensors
from controllers.ppo import SHIPPED_POLICY, load_card
from controllers.typed_config import ConfigError
from studies import evaluate_ppo, ship_policy
from studies.harness.cli import run_cli
from studies.harness.results_files import ResultsFileError
from studies.train_ppo import parser as train_parser
from studies.training.checkpoint_evaluation import SeedOverlapError, training_scores
from studies.training.ppo_run import train
from studies.training.ppo_setup import checkpoint_path


@pytest.fixture(scope="module")
def run(tmp_path_factory) -> Path:
    """512 steps from the shipped policy's tensors: checkpoints at 0 (the start) and 512."""
    out = tmp_path_factory.mktemp("train") / "tiny_s0"
    yaw = load_card(SHIPPED_POLICY).yaw_fraction
    train(train_parser().parse_args(["--out", str(out), "--steps", "512", "--n-envs", "1", "--eval-every", "0",
                                     "--eval-episodes", "1", "--eval-max-steps", "30", "--init", str(SHIPPED_POLICY),
                                     "--no-tensorboard", "--quiet", "--set", "sb3.n_steps=256",
                                     "--set", "sb3.n_epochs=1", "--set", f"training.yaw_fraction={yaw}"]))
    return out


def _experiment(root: Path, **changes) -> Path:
    doc = {"name": "tiny", "kind": "ppo_finetune", "purpose": "a smoke test of the shipping path",
           "command": "python studies/train_ppo.py --init {init} --seed {seed} --out runs/tiny_s{seed}",
           "overrides": {}, "seeds": {"training": [0], "selection": [10000, 10019],
                                      "evaluation": {"case_study": [0, 24], "heldout": [10100, 10119]}},
           "selection_rule": "kept up to 0.6, then the lowest mean |d - d*|",
           "selection": {"bar": 0.6, "max_steps": 30},
           "result": {"headline": "not evaluated yet"}, "regenerate": {"train": ["see command"]}}
    doc.update(changes)
    path = root / "results" / "experiments" / "tiny.yaml"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(yaml.safe_dump(doc, sort_keys=False))
    return path


def test_train_evaluate_ship(run, tmp_path):
    path = _experiment(tmp_path)
    assert evaluate_ppo.main(["tiny", str(run), "--candidates", "2", "--episodes", "2", "--heldout", "heldout",
                              "--root", str(tmp_path)]) == 0
    result = yaml.safe_load(path.read_text())["result"]
    evaluation = result["evaluation"]
    assert [c["step"] for c in evaluation["candidates"]] == [0, 512]  # both evaluated checkpoints, in step order
    assert all(c["kept"].endswith("/2") for c in evaluation["candidates"])
    assert evaluation["selection_seeds"] == [10000, 10001] and evaluation["heldout"]["seeds"] == [10100, 10101]
    step = evaluation["chosen"]["step"]
    assert result["headline"].startswith(f"chose tiny_s0@{step}: kept")

    dest = tmp_path / "shipped" / "policy.pt"
    assert ship_policy.main(["tiny", "--dest", str(dest), "--root", str(tmp_path)]) == 0
    assert same_tensors(dest, checkpoint_path(run, step))
    card = json.loads(dest.with_suffix(".json").read_text())
    assert (card["training"]["experiment"], card["training"]["step"]) == ("tiny", step)
    assert load_card(dest).yaw_fraction == load_card(SHIPPED_POLICY).yaw_fraction  # flown on the run's table
    assert "shipped_policy" not in yaml.safe_load(path.read_text())["result"]  # a trial ship claims nothing


def test_selection_seeds_that_touch_the_case_studies_are_refused_before_anything_flies(run, tmp_path):
    _experiment(tmp_path, seeds={"training": [0], "selection": [20, 39], "evaluation": {"case_study": [0, 24]}})
    with pytest.raises(SeedOverlapError, match="selection seeds 20-24 are case-study seeds"):
        evaluate_ppo.main(["tiny", str(run), "--root", str(tmp_path)])
    _experiment(tmp_path, seeds={"training": [0], "selection": [10000, 10019], "evaluation": {"h": [10010, 10109]}})
    with pytest.raises(SeedOverlapError, match="held-out seeds 10010-10019 took part in the selection"):
        evaluate_ppo.main(["tiny", str(run), "--heldout", "h", "--root", str(tmp_path)])


def test_ship_refuses_an_experiment_that_chose_nothing(tmp_path):
    _experiment(tmp_path)
    with pytest.raises(ConfigError, match="records no chosen checkpoint: run studies/evaluate_ppo.py"):
        ship_policy.main(["tiny", "--dest", str(tmp_path / "p.pt"), "--root", str(tmp_path)])


def test_shipping_to_the_shipped_path_moves_the_claim_to_this_experiment(run, tmp_path, monkeypatch):
    import controllers.ppo

    path = _experiment(tmp_path)
    before = tmp_path / "results" / "experiments" / "before.yaml"
    old = yaml.safe_load(path.read_text())
    old.update(name="before", result={"headline": "shipped once", "shipped_policy": {"seed": 1, "step": 9}})
    before.write_text(yaml.safe_dump(old, sort_keys=False))
    evaluate_ppo.main(["tiny", str(run), "--episodes", "1", "--root", str(tmp_path)])
    monkeypatch.setattr(controllers.ppo, "SHIPPED_POLICY", tmp_path / "data" / "ppo_policy.pt")
    assert ship_policy.main(["tiny", "--root", str(tmp_path)]) == 0
    assert (tmp_path / "data" / "ppo_policy.json").is_file()
    assert yaml.safe_load(path.read_text())["result"]["shipped_policy"]["path"] == "controllers.ppo.SHIPPED_POLICY"
    assert "shipped_policy" not in yaml.safe_load(before.read_text())["result"]


def test_runs_are_recorded_from_the_root_so_ship_finds_them_from_any_folder(run, tmp_path, monkeypatch):
    root, elsewhere = tmp_path / "repo", tmp_path / "elsewhere"
    path = _experiment(root)
    shutil.copytree(run, root / "runs" / run.name)
    elsewhere.mkdir()
    monkeypatch.chdir(elsewhere)  # the run named from this folder, the root from here too
    assert evaluate_ppo.main(["tiny", f"../repo/runs/{run.name}", "--episodes", "1", "--root", "../repo"]) == 0
    evaluation = yaml.safe_load(path.read_text())["result"]["evaluation"]
    assert evaluation["runs"] == [f"runs/{run.name}"] and evaluation["chosen"]["run"] == f"runs/{run.name}"
    monkeypatch.chdir(root / "runs")  # another folder again: ship resolves the run against --root
    dest = tmp_path / "shipped" / "policy.pt"
    assert ship_policy.main(["tiny", "--dest", str(dest), "--root", str(root)]) == 0
    assert same_tensors(dest, checkpoint_path(root / "runs" / run.name, evaluation["chosen"]["step"]))


def test_a_run_outside_the_root_is_recorded_absolute(run, tmp_path):
    path = _experiment(tmp_path)
    assert evaluate_ppo.main(["tiny", str(run), "--episodes", "1", "--root", str(tmp_path)]) == 0
    assert yaml.safe_load(path.read_text())["result"]["evaluation"]["chosen"]["run"] == run.resolve().as_posix()


HEADER = "timesteps,kept,episodes,mean_abs_error,mean_length,mean_return\n"


@pytest.mark.parametrize(("text", "message"), [
    (HEADER + "0,1,2,3.5,30.0,-1.0\n512,1,2", "evaluations.csv line 3 has 3 fields, the header 6: the file is cut"),
    (HEADER + "0,1,2,abc,30.0,-1.0\n", "evaluations.csv line 2: mean_abs_error is 'abc', not a number"),
    (HEADER + "0,3,2,1.0,30.0,-1.0\n", "evaluations.csv line 2: kept 3 of episodes 2: allowed whole numbers"),
    (HEADER + "0,1,2,1.0,30.0,nan\n", "evaluations.csv line 2: mean_return is 'nan': allowed a finite number"),
    ("timesteps,kept\n0,1\n", "evaluations.csv has no column episodes, mean_abs_error, mean_length, mean_return"),
    ("", "evaluations.csv has no column timesteps"),
], ids=["cut-short", "not-a-number", "kept-above-episodes", "nan", "other-header", "empty"])
def test_a_damaged_evaluations_file_names_the_file_and_the_line(tmp_path, text, message):
    (tmp_path / "evaluations.csv").write_text(text)
    with pytest.raises(ResultsFileError, match=message):
        training_scores(tmp_path)


def test_evaluate_refuses_a_damaged_evaluations_file_in_one_line(tmp_path, capsys):
    _experiment(tmp_path)
    folder = tmp_path / "cut"
    folder.mkdir()
    (folder / "evaluations.csv").write_text(HEADER + "0,1,")
    with pytest.raises(SystemExit) as stop:
        run_cli("evaluate_ppo.py", lambda: evaluate_ppo.main(["tiny", str(folder), "--root", str(tmp_path)]))
    err = capsys.readouterr().err
    assert stop.value.code == 2 and err.count("\n") == 1, err
    assert f"{folder / 'evaluations.csv'} line 2 has 3 fields" in err


@pytest.mark.parametrize("flag", ["--max-steps", "--episodes"])
@pytest.mark.parametrize("value", ["0", "-3"])
def test_a_non_positive_episode_length_or_count_is_refused_not_replaced(tmp_path, flag, value):
    _experiment(tmp_path)  # 0 has no meaning of its own: the file's selection.max_steps is the default
    with pytest.raises(ConfigError, match=f"^{flag} {value} is invalid: allowed 1 or more$"):
        evaluate_ppo.main(["tiny", str(tmp_path / "no_run"), flag, value, "--root", str(tmp_path)])


def test_an_experiment_without_selection_seeds_flies_nothing(tmp_path):
    _experiment(tmp_path, seeds={"training": [0], "selection": [], "evaluation": {}})
    with pytest.raises(ConfigError, match="tiny.yaml has no selection seeds"):
        evaluate_ppo.main(["tiny", str(tmp_path / "no_run"), "--root", str(tmp_path)])
