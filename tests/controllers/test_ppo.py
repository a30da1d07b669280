"""PPO: training runs, selects and resumes, the controller sees what the env sees, bad policy files fail clearly."""

import json
import shutil
import subprocess
from argparse import Namespace
from pathlib import Path

import numpy as np
import pytest
import torch
from cli_scripts import command

from controllers.actions import action_commands
from controllers.base import ControllerContext, VelocityCommand
from controllers.policy_file import read_state_dict, same_tensors
from controllers.ppo import SHIPPED_POLICY, PolicyCard, PolicyError, PpoConfig, PpoPolicy, load_card
from controllers.typed_config import ConfigError
from sim import ActiveTrackingEnv
from studies.train_ppo import parser
from studies.training.ppo_run import TRAIN_SEED_BASE, checkpoint_path, train
from studies.training.selection_protocol import CASE_STUDY_SEEDS, SELECTION_BAR, SELECTION_SEED, selection_seeds

ROOT = Path(__file__).resolve().parents[2]
SHIPPED_YAW = load_card(SHIPPED_POLICY).yaw_fraction if SHIPPED_POLICY.exists() else 0.5  # the shipped table
OTHER_YAW = 0.5 if SHIPPED_YAW == 1.0 else 1.0  # another table, for a fine-tune that flies its own


def _args(out: Path, steps: int, resume: bool = False, *extra: str) -> Namespace:
    args = parser().parse_args(["--out", str(out), "--steps", str(steps), "--n-envs", "2", "--vec-env", "dummy",
                                "--eval-every", "1024", "--eval-episodes", "2", "--eval-max-steps", "120",
                                "--checkpoint-every", "1024", "--recipe", "shaped", "--no-tensorboard", "--quiet",
                                "--set", "sb3.n_steps=256", "--set", "sb3.batch_size=128", "--set", "sb3.n_epochs=2",
                                *extra])
    args.resume = resume
    return args


@pytest.fixture(scope="module")
def trained(tmp_path_factory) -> Path:
    """A 2048-step run of the shaped recipe (a few seconds; VecNormalize, shaping), then resumed to 3072."""
    out = tmp_path_factory.mktemp("ppo") / "run"
    first = train(_args(out, 2048))
    assert first["timesteps"] == 2048
    second = train(_args(out, 3072, resume=True))
    assert second["timesteps"] == 3072
    return out


def test_training_resumes_from_its_newest_checkpoint_and_writes_its_logs(trained):
    segments = json.loads((trained / "segments.json").read_text())
    assert [s["until_timesteps"] for s in segments] == [2048, 3072]
    assert segments[1]["resumed_from"] == "ppo_2048_steps.zip"
    episodes = np.loadtxt(trained / "episodes.csv", delimiter=",", skiprows=1, ndmin=2)
    assert len(episodes) > 0 and np.all(np.diff(episodes[:, 0]) >= 0)  # logged in step order across the resume
    assert np.all((episodes[:, 2] >= 1) & (episodes[:, 2] <= 1000))  # the shaped recipe's 1000-step episodes
    evals = np.loadtxt(trained / "evaluations.csv", delimiter=",", skiprows=1, ndmin=2)
    assert evals[:, 0].tolist() == [1024, 2048, 3072]  # one evaluation per --eval-every, none repeated on resume
    assert np.all(evals[:, 2] == 2) and np.all(evals[:, 4] <= 120)
    card = json.loads((trained / "policy.json").read_text())
    assert card["training"]["timesteps"] == 3072 and card["training"]["seed"] == 0
    assert card["training"]["selection"]["evaluations"] == 3
    assert (trained / "learning_curves.png").stat().st_size > 0
    progress = (trained / "progress_0" / "progress.csv").read_text().splitlines()[0].split(",")
    assert {"train/entropy_loss", "train/approx_kl", "train/clip_fraction"} <= set(progress)


def test_the_same_seed_and_config_train_the_same_tensors(trained, tmp_path):
    """Training is deterministic on one machine: a second run of the fixture's first segment gives its
    2048-step checkpoint bit for bit, with the same evaluations, training episodes and frozen
    normalisation (a full 700,416-step run of the ``dw6yaw`` recipe reproduced the same way)."""
    again = tmp_path / "run"
    train(_args(again, 2048))
    assert same_tensors(checkpoint_path(trained, 2048), checkpoint_path(again, 2048))
    lines = (trained / "evaluations.csv").read_text().splitlines()
    assert (again / "evaluations.csv").read_text().splitlines() == lines[:3]  # header, 1024, 2048
    ours = (again / "episodes.csv").read_text().splitlines()
    assert ours == (trained / "episodes.csv").read_text().splitlines()[:len(ours)]
    stats = checkpoint_path(trained, 2048).with_suffix(".json")
    assert json.loads(checkpoint_path(again, 2048).with_suffix(".json").read_text()) == json.loads(stats.read_text())


def test_the_shipped_file_is_the_best_evaluated_checkpoint(trained):
    rows = np.loadtxt(trained / "evaluations.csv", delimiter=",", skiprows=1, ndmin=2)
    card = json.loads((trained / "policy.json").read_text())
    bar = card["training"]["selection"]["bar"]
    assert bar == SELECTION_BAR
    # most episodes kept up to the bar, then lowest mean |d - d*|, the earliest of ties
    best = sorted(rows.tolist(), key=lambda r: (-min(r[1] / r[2], bar), r[3], r[0]))[0]
    assert card["training"]["selection"]["selected"]["timesteps"] == int(best[0])
    shipped = read_state_dict(trained / "policy.pt")
    selected = read_state_dict(checkpoint_path(trained, int(best[0])))
    assert shipped.keys() == selected.keys()
    assert all(torch.equal(shipped[k], selected[k]) for k in shipped)  # the very weights, as tensors only


def test_selection_and_training_seeds_never_touch_the_case_study_seeds():
    """Seeds 0-24 fly the case studies; selecting a checkpoint on them would be peeking."""
    from studies.case_study import parser as case_parser

    defaults = case_parser().parse_args([])
    case_seeds = set(range(defaults.seed, defaults.seed + defaults.episodes))
    assert case_seeds == set(CASE_STUDY_SEEDS)
    assert not case_seeds & set(selection_seeds())
    assert selection_seeds()[0] == SELECTION_SEED
    assert max(selection_seeds()) < TRAIN_SEED_BASE  # training env i of seed s starts at 1e6 + 1000 s + i


def test_the_card_round_trips_with_its_normalisation(trained):
    card = load_card(trained / "policy.pt")
    assert card.normalization is not None and len(card.normalization.mean) == 45
    again = PolicyCard.from_json(json.loads(json.dumps(card.to_json())), "copy")
    assert again == card


def test_env_and_controller_build_identical_observations(trained):
    env = ActiveTrackingEnv()
    sc = env.config.scenario
    ctl = PpoPolicy(PpoConfig(policy=str(trained / "policy.pt")))
    ctl.reset(ControllerContext(sc.dt, env.intrinsics, sc.desired_distance, env.limits))
    obs, info = env.reset(seed=3)
    commands = action_commands(env.limits, 1.0, 0.5)
    detections = 0
    for _ in range(120):
        cmd = ctl.act(info["measurement"])
        np.testing.assert_array_equal(ctl.last_observation, obs)  # same code, same stream: bit-identical
        assert cmd == commands[ctl.last_action]
        normalised = ctl.card.normalization.apply(obs)
        assert ctl.last_action == int(ctl._policy.predict(normalised, deterministic=True)[0])  # SB3's own choice
        obs, _, term, trunc, info = env.step(env.command_to_action(cmd))
        detections += info["measurement"].box is not None
        if term or trunc:
            break
    env.close()
    assert detections > 0  # the stream had boxes in it, not only the all-zero rows


@pytest.mark.skipif(not SHIPPED_POLICY.exists(), reason="no shipped policy yet")
def test_the_shipped_policy_loads_and_acts_within_the_action_table():
    env = ActiveTrackingEnv()
    sc = env.config.scenario
    ctl = PpoPolicy()
    ctl.reset(ControllerContext(sc.dt, env.intrinsics, sc.desired_distance, env.limits))
    _, info = env.reset(seed=0)
    cmd = ctl.act(info["measurement"])
    env.close()
    assert isinstance(cmd, VelocityCommand) and cmd in action_commands(env.limits)
    assert ctl.card.training["selection"]["selected"]["timesteps"] > 0


def test_missing_policy_file_names_the_path(tmp_path):
    with pytest.raises(PolicyError, match="policy .*nope.pt does not exist"):  # the policy, not its card
        PpoPolicy(PpoConfig(policy=str(tmp_path / "nope.pt")))


def test_corrupt_policy_file_is_a_clear_error(trained, tmp_path):
    shutil.copy(trained / "policy.json", tmp_path / "bad.json")
    (tmp_path / "bad.zip").write_bytes(b"not a zip at all")
    # the card records the trained policy's sha256: these bytes are refused as not that file
    with pytest.raises(PolicyError, match="bad.zip is corrupt or not the one its model card describes"):
        PpoPolicy(PpoConfig(policy=str(tmp_path / "bad.zip")))


def test_incompatible_policy_is_refused(trained, tmp_path):
    shutil.copy(trained / "policy.pt", tmp_path / "p.pt")
    card = json.loads((trained / "policy.json").read_text())
    card["observation"]["history"] = 3  # a card promising 27 features for a 45-feature network
    (tmp_path / "p.json").write_text(json.dumps(card))
    with pytest.raises(PolicyError, match="normalization has 45 entries; the observation has 27"):
        PpoPolicy(PpoConfig(policy=str(tmp_path / "p.pt")))
    card["normalization"] = None
    (tmp_path / "p.json").write_text(json.dumps(card))
    with pytest.raises(PolicyError, match=r"expects observations of shape \(45,\)"):
        PpoPolicy(PpoConfig(policy=str(tmp_path / "p.pt")))
    card["observation"]["history"] = 5
    card["actions"]["table"] = card["actions"]["table"][:-1]
    (tmp_path / "p.json").write_text(json.dumps(card))
    with pytest.raises(PolicyError, match="action table"):
        PpoPolicy(PpoConfig(policy=str(tmp_path / "p.pt")))


@pytest.mark.parametrize("argv, needle", [
    (["--steps", "-5"], "--steps -5 is invalid"),
    (["--n-envs", "0"], "--n-envs 0 is invalid"),
    (["--set", "sb3.gamma=1.5"], "sb3.gamma=1.5 is invalid"),
    (["--set", "ppo.gamma=0.9"], "the PPO hyperparameters are sb3.*"),
    (["--set", "nope.x=1"], "'nope' is unknown"),
    (["--resume"], "is not a training run folder"),
    (["--init", "missing.pt"], "policy missing.pt is not a file"),
])
def test_train_cli_bad_input_is_one_line_and_exit_2(tmp_path, argv, needle):
    out = tmp_path / "run"
    proc = subprocess.run([*command("train_ppo.py"), "--out", str(out), *argv],
                          capture_output=True, text=True, cwd=ROOT, timeout=120)
    assert proc.returncode == 2, proc.stderr
    assert proc.stderr.count("\n") == 1 and needle in proc.stderr
    assert not out.exists() or not any(out.iterdir())  # nothing half-written


@pytest.mark.parametrize("tamper", ["changed", "foreign"])
def test_resume_refuses_a_checkpoint_the_run_did_not_write(trained, tmp_path, tamper):
    """Resuming unpickles the newest checkpoint: only a file whose sha256 the run recorded is loaded."""
    run = tmp_path / "run"
    shutil.copytree(trained, run)
    newest = checkpoint_path(run, 3072)
    if tamper == "changed":
        newest.write_bytes(newest.read_bytes() + b"\0")
        needle = "changed since this run wrote it"
    else:
        shutil.copy(newest, checkpoint_path(run, 9999))  # dropped in: newer than anything the run saved
        shutil.copy(newest.with_suffix(".json"), checkpoint_path(run, 9999).with_suffix(".json"))
        needle = "was not written by this run"
    with pytest.raises(ConfigError, match=needle):
        train(_args(run, 12000, resume=True))


def test_resume_unpickles_nothing_and_continues_from_the_checkpoint_s_weights(trained, tmp_path, monkeypatch):
    """SB3's PPO.load would unpickle the zip's data entry; resuming must not need it."""
    from stable_baselines3 import PPO

    from studies.training.ppo_run import _resumed
    from studies.training.ppo_setup import load_setup, make_vec

    def refuse(*args, **kwargs):
        raise AssertionError("PPO.load unpickles; resume must not call it")

    monkeypatch.setattr(PPO, "load", refuse)
    run = tmp_path / "run"
    shutil.copytree(trained, run)
    checkpoint = checkpoint_path(run, 3072)
    setup = load_setup(run)
    env = make_vec(setup, 0)
    model = _resumed(checkpoint, env, setup)
    env.close()
    saved = read_state_dict(checkpoint)
    assert model.num_timesteps == 3072
    assert all(torch.equal(model.policy.state_dict()[k], saved[k]) for k in saved)
    train(_args(run, 4096, resume=True))  # and a whole resumed run, with PPO.load refusing
    assert json.loads((run / "segments.json").read_text())[-1]["until_timesteps"] == 4096


@pytest.fixture(scope="module")
def fine_tuned(tmp_path_factory) -> Path:
    """512 steps from the shipped policy's tensors (a fine-tune, a few seconds)."""
    out = tmp_path_factory.mktemp("ft") / "ppo_ft_s0"
    train(parser().parse_args(["--out", str(out), "--steps", "512", "--n-envs", "1", "--eval-every", "0",
                               "--eval-episodes", "1", "--eval-max-steps", "30", "--init", str(SHIPPED_POLICY),
                               "--no-tensorboard", "--quiet", "--set", "sb3.n_steps=256", "--set", "sb3.n_epochs=1",
                               "--set", f"training.yaw_fraction={SHIPPED_YAW}"]))
    return out


def test_init_starts_the_run_from_the_files_tensors_and_scores_that_start(fine_tuned):
    """A fine-tune: step 0's checkpoint holds exactly the --init file's tensors, it is evaluated (so the
    start is a candidate of the selection), and the setup names the file by its sha256."""
    from studies.harness.content_hash import sha256_file
    from studies.training.ppo_setup import load_setup

    out = fine_tuned
    start, shipped = read_state_dict(checkpoint_path(out, 0)), read_state_dict(SHIPPED_POLICY)
    assert sorted(start) == sorted(shipped) and all(torch.equal(start[k], shipped[k]) for k in shipped)
    evals = np.loadtxt(out / "evaluations.csv", delimiter=",", skiprows=1, ndmin=2)
    assert evals[:, 0].tolist() == [0, 512]
    setup = load_setup(out)
    assert (setup.init, setup.init_sha256) == (str(SHIPPED_POLICY), sha256_file(SHIPPED_POLICY))
    moved = read_state_dict(checkpoint_path(out, 512))
    assert not torch.equal(moved["action_net.weight"], shipped["action_net.weight"])  # and training moved it


def test_init_refuses_another_network_and_a_normalised_start(trained, tmp_path):
    from stable_baselines3 import PPO

    from controllers.policy_file import write_state_dict
    from studies.training.ppo_setup import TrainingSetup, initial_weights, make_vec, recipe

    sb3, options = recipe("authors", {})
    setup = TrainingSetup(n_envs=1, vec_env="dummy", recipe="authors", sb3=sb3, training=options)
    env = make_vec(setup, 0)
    model = PPO("MlpPolicy", env, seed=0, device="cpu", **sb3.sb3_kwargs())
    wide = {k: torch.zeros(v.shape[0] + 1, *v.shape[1:]) if k == "action_net.weight" else v
            for k, v in read_state_dict(SHIPPED_POLICY).items()}
    write_state_dict(wide, tmp_path / "wide.pt")
    with pytest.raises(ConfigError, match=r"does not fit this run's network: .*other shapes \['action_net.weight'\]"):
        initial_weights(model, tmp_path / "wide.pt")
    with pytest.raises(ConfigError, match="trained on normalised observations"):
        initial_weights(model, trained / "policy.pt")  # the shaped recipe's card records its statistics
    env.close()
    with pytest.raises(ConfigError, match="never saw normalised observations"):
        TrainingSetup(recipe="shaped", training=recipe("shaped", {})[1], init="p.pt", init_sha256="0" * 64)
