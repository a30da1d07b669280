"""DAgger from the oracle: reproducible, resumable, labelled by the expert, its recipe and run folder checked."""

import subprocess

import numpy as np
import pytest
import torch
from cli_scripts import command

from controllers.base import ControllerContext, Limits
from controllers.distilled import Distilled
from controllers.student_network import StudentCard, StudentNetwork
from controllers.typed_config import ConfigError
from sim.env import ActiveTrackingEnv
from sim.privileged import privileged_state
from studies.distill.dagger import RunFolderError, read_progress, student_path, train
from studies.distill.network import StudentMlp, weights
from studies.distill.recipe import TRAINING_SEED, load_recipe
from studies.distill.rollout import RolloutTask, env_config, roll
from studies.distill.selection import Score
from studies.reference.oracle import Oracle

TINY = {"iterations": 2, "max_steps": 40, "mixture": {"nominal": 1, "low_amp": 0, "high_amp": 1, "evasive_medium": 0,
                                                        "figure_eight": 0, "helix": 0, "smooth_random": 0},
        "network": {"hidden": [8]}, "fit": {"epochs": 2, "batch_size": 16}}


def _tensors(run, iteration):
    return torch.load(student_path(run, iteration), weights_only=True)


def test_the_same_seed_gives_the_same_weights_and_a_resume_continues_bit_for_bit(tmp_path):
    """Run ``c`` stops after one iteration and is resumed with two: it ends where a straight run does."""
    recipe = load_recipe("dagger", TINY)
    train(recipe, tmp_path / "a", workers=1, progress=False, tensorboard=False)
    train(recipe, tmp_path / "b", workers=2, progress=False, tensorboard=False)  # worker count changes nothing
    one = load_recipe("dagger", {**TINY, "iterations": 1})
    train(one, tmp_path / "c", workers=1, progress=False, tensorboard=False)
    train(recipe, tmp_path / "c", workers=1, resume=True, progress=False, tensorboard=False)  # extended to 2
    a = _tensors(tmp_path / "a", 1)
    for other in ("b", "c"):
        b = _tensors(tmp_path / other, 1)
        assert a.keys() == b.keys() and all(torch.equal(a[k], b[k]) for k in a), other
    rows = read_progress(tmp_path / "a")
    assert [float(r["beta"]) for r in rows] == [1.0, 0.5]  # iteration 0 is behaviour cloning
    assert float(rows[0]["student_step_fraction"]) == 0.0 and 0.2 < float(rows[1]["student_step_fraction"]) < 0.8
    data = [np.load(tmp_path / "a" / "data" / f"iter_{i:02d}.npz")["labels"] for i in (0, 1)]
    assert int(rows[1]["samples"]) == sum(map(len, data))  # the aggregate: both iterations' states


def test_a_resume_after_a_half_finished_iteration_flies_it_again(tmp_path):
    """A stop after an iteration's data and student were written but before its progress row: the
    resume flies that iteration again and ends where a straight run does."""
    recipe = load_recipe("dagger", TINY)
    train(recipe, tmp_path / "a", workers=1, progress=False, tensorboard=False)
    train(recipe, tmp_path / "b", workers=1, progress=False, tensorboard=False)
    progress = tmp_path / "b" / "progress.csv"
    progress.write_text("".join(progress.read_text().splitlines(keepends=True)[:2]))  # header and iteration 0
    student_path(tmp_path / "b", 1).write_bytes(b"half")  # what a stop mid-write could leave
    assert len(read_progress(tmp_path / "b")) == 1
    train(recipe, tmp_path / "b", workers=1, resume=True, progress=False, tensorboard=False)
    a, b = _tensors(tmp_path / "a", 1), _tensors(tmp_path / "b", 1)
    assert all(torch.equal(a[k], b[k]) for k in a) and len(read_progress(tmp_path / "b")) == 2


def test_the_student_flies_and_the_expert_still_labels():
    """With beta 0 every step flies the student, and the labels are the expert's, not the student's."""
    recipe = load_recipe("dagger", TINY)
    torch.manual_seed(0)
    model = StudentMlp(recipe.observation.size, (8,), "relu")
    card = StudentCard(recipe.observation, (0.0,) * recipe.observation.size, (1.0,) * recipe.observation.size,
                       "relu", (8,))
    r = roll(RolloutTask("nominal", TRAINING_SEED + 3, 0.0, 30, "projected", recipe.observation, weights(model),
                         card.to_json()))
    student = Distilled(network=StudentNetwork.from_state(weights(model), card, "test"))
    student.reset(ControllerContext(0.1, ActiveTrackingEnv().intrinsics, 8.0, Limits(), 0))
    own = np.array([np.clip(student.network(o), -1, 1) for o in r.observations])
    assert r.student_steps == len(r.labels) == len(r.observations)
    assert np.abs(r.labels - own).max() > 0.1  # an untrained student's commands are not the oracle's


def test_choosing_and_shipping_refuse_bad_input_in_one_line(tmp_path):
    (tmp_path / "empty").mkdir()
    train(load_recipe("dagger", {**TINY, "iterations": 1}), tmp_path / "run", workers=1, progress=False,
          tensorboard=False)
    for script, args, needle in (
            ("evaluate_distilled.py", [str(tmp_path / "empty")], "recipe.json is missing"),
            ("ship_distilled.py", [str(tmp_path / "run")], "no selection.json"),
            ("ship_distilled.py", [str(tmp_path / "run"), "--dest", str(tmp_path / "x.json")], "allowed a .pt")):
        proc = subprocess.run(command(script, *args), capture_output=True, text=True, timeout=60)
        lines = proc.stderr.strip().splitlines()
        assert proc.returncode == 2 and len(lines) == 1 and needle in lines[0], (script, proc.stderr)


def test_a_run_folder_is_refused_for_another_run(tmp_path):
    recipe = load_recipe("dagger", {**TINY, "iterations": 1})
    with pytest.raises(RunFolderError, match="no run to resume"):
        train(recipe, tmp_path / "r", resume=True, progress=False, tensorboard=False)
    train(recipe, tmp_path / "r", workers=1, progress=False, tensorboard=False)
    with pytest.raises(RunFolderError, match="already holds a run"):
        train(recipe, tmp_path / "r", workers=1, progress=False, tensorboard=False)
    (tmp_path / "other").mkdir()
    (tmp_path / "other" / "notes.txt").write_text("mine")
    with pytest.raises(RunFolderError, match="not empty and holds no run"):
        train(recipe, tmp_path / "other", workers=1, progress=False, tensorboard=False)
    (tmp_path / "broken").mkdir()
    (tmp_path / "broken" / "recipe.json").write_text('{"recipe": {}}')
    with pytest.raises(RunFolderError, match="not a run's record"):
        train(recipe, tmp_path / "broken", resume=True, progress=False, tensorboard=False)
    with pytest.raises(RunFolderError, match="another recipe"):
        train(load_recipe("dagger", {**TINY, "seed": 3}), tmp_path / "r", resume=True, progress=False,
              tensorboard=False)


def test_every_step_is_labelled_with_the_oracles_command():
    """With beta 1 the rollout is the oracle's own flight: replaying it gives the same commands."""
    task = RolloutTask("nominal", TRAINING_SEED + 7, 1.0, 30, "projected", load_recipe("dagger").observation)
    r = roll(task)
    config = env_config("nominal", 30, "projected")
    env = ActiveTrackingEnv(config)
    _, info = env.reset(seed=task.seed)
    sc = config.scenario
    oracle = Oracle()
    oracle.reset(ControllerContext(sc.dt, env.intrinsics, sc.desired_distance, env.limits, task.seed))
    for k in range(len(r.labels)):
        oracle.observe(privileged_state(info["truth"], env.maneuver, env.t, sc.dt, oracle.lookahead))
        cmd = oracle.act(info["measurement"])
        assert np.allclose(r.labels[k], cmd.as_array() / env.limits.as_array(), atol=1e-6), k
        _, _, term, trunc, info = env.step(env.command_to_action(cmd))
        if term or trunc:
            break
    assert r.kept and r.student_steps == 0 and r.observations.shape == (30, 10 * 14)


@pytest.mark.parametrize("override, message", [
    ({"selection": {"seed": 40050}}, "selection seeds 40050-40079 are invalid"),  # the held-out seeds
    ({"selection": {"seed": 0}}, "selection seeds 0-29 are invalid"),  # the case studies'
    ({"selection": {"seed": 99990}}, "selection seeds 99990-100019 are invalid"),  # into the training seeds
    ({"selection": {"distributions": []}}, "selection.distributions"),
    ({"mixture": {"nominal": 1001}}, "from 1 to 1000 episodes"),
    ({"mixture": {"nowhere": 3}}, "nowhere"),
    ({"beta": {"decay": 1.5}}, "beta"),
    ({"network": {"activation": "sigmoid"}}, "network.activation"),
])
def test_a_bad_recipe_is_refused_naming_the_value(override, message):
    with pytest.raises(ConfigError, match=message):
        load_recipe("dagger", override)


def test_the_selection_rule_counts_kept_then_closeness_then_lateness():
    a = Score(3, {"nominal": 29, "high_amp": 10}, {"nominal": 0.5, "high_amp": 0.9})
    b = Score(4, {"nominal": 28, "high_amp": 12}, {"nominal": 0.9, "high_amp": 1.5})
    c = Score(5, {"nominal": 28, "high_amp": 12}, {"nominal": 0.8, "high_amp": 1.5})
    d = Score(6, {"nominal": 28, "high_amp": 12}, {"nominal": 0.8, "high_amp": 1.5})
    assert max([a, b, c], key=lambda s: s.key) is c
    assert max([a, b, c, d], key=lambda s: s.key) is d


def test_the_training_command_refuses_bad_input_in_one_line(tmp_path):
    for args, needle in ((["--set", "iterations=0"], "iterations=0"), (["--recipe", "nope"], "nope"),
                         (["--workers", "0"], "--workers=0")):
        proc = subprocess.run(command("train_distilled.py", "--out", str(tmp_path / "x"), *args), capture_output=True,
                              text=True, timeout=60)
        lines = proc.stderr.strip().splitlines()
        assert proc.returncode == 2 and len(lines) == 1 and needle in lines[0], proc.stderr
