"""The PPO training recipe's help keeps the task: shaping is potential-based, normalisation is frozen
into the card and applied by the controller exactly as the training env applied it."""

import dataclasses
import json
import math
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest

from controllers.ppo import PpoConfig, PpoPolicy
from controllers.typed_config import ConfigError, from_dict, load_yaml
from sim import ActiveTrackingEnv
from sim.config import EnvConfig
from sim.discrete import DiscreteActions
from sim.maneuvers import SineManeuver
from studies.train_ppo import parser
from studies.training import ppo_selection
from studies.training.ppo_recipes import recipe_names
from studies.training.ppo_run import train
from studies.training.ppo_selection import evaluation_config
from studies.training.ppo_setup import (
    DistanceShaping,
    MixedManeuvers,
    PpoHyperparameters,
    TrainingOptions,
    TrainingSetup,
    make_vec,
    off_axis_angle,
    recipe,
    restore_normalization,
)

HOVER = 12
TURN_LEFT = 2


def test_distance_shaping_adds_gamma_phi_next_minus_phi_and_zero_potential_when_terminal():
    gamma, coef = 0.9, 0.5
    env = DistanceShaping(DiscreteActions(ActiveTrackingEnv(EnvConfig(perception="projected"))), coef, gamma)
    _, info = env.reset(seed=4)
    phi = -coef * abs(info["truth"].distance - 8.0)
    task = 0.0
    for _ in range(1000):  # hovering, the target drifts out of view and the episode ends "lost"
        _, shaped, terminated, truncated, info = env.step(HOVER)
        task += info["reward_terms"].total
        phi_next = 0.0 if terminated else -coef * abs(info["truth"].distance - 8.0)
        assert shaped - info["reward_terms"].total == pytest.approx(gamma * phi_next - phi, abs=1e-12)
        phi = phi_next
        if terminated or truncated:
            break
    env.close()
    assert terminated and info["termination"] == "lost"
    assert info["task_return"] == pytest.approx(task, abs=1e-9)  # the learning curves log the paper's return


def test_centring_adds_its_potential_on_the_true_off_axis_angle():
    """``training.centring`` c: Phi = -coef |d - d*| - c theta, theta the true line of sight's angle
    off the optical axis, zero at a terminal state; exact to rounding (1e-12)."""
    gamma, coef, centring = 0.9, 0.5, 16.0
    env = DistanceShaping(DiscreteActions(ActiveTrackingEnv(EnvConfig(perception="projected"))), coef, gamma,
                          centring=centring)

    def phi(truth):
        return -coef * abs(truth.distance - 8.0) - centring * off_axis_angle(truth)

    _, info = env.reset(seed=4)
    previous, turned = phi(info["truth"]), 0.0
    for _ in range(40):  # turning left: the target moves off the axis, and the potential falls
        _, shaped, terminated, truncated, info = env.step(2)
        now = 0.0 if terminated else phi(info["truth"])
        assert shaped - info["reward_terms"].total == pytest.approx(gamma * now - previous, abs=1e-12)
        turned = max(turned, off_axis_angle(info["truth"]))
        previous = now
        if terminated or truncated:
            break
    env.close()
    assert turned > 0.3  # the angle term was exercised: the target ended 17+ degrees off the axis


def test_the_off_axis_angle_is_the_angle_to_the_optical_axis():
    env = ActiveTrackingEnv(EnvConfig(perception="projected"))
    _, info = env.reset(seed=1)
    env.close()
    truth = dataclasses.replace(info["truth"], camera_position=np.zeros(3), camera_rotation=np.eye(3))
    for target, angle in (([0, 0, 5], 0.0), ([3, 0, 3], math.pi / 4), ([0, -2, 0], math.pi / 2),
                          ([0, 0, -1], math.pi)):  # optical axes: x right, y down, z forward
        moved = dataclasses.replace(truth, target_position=np.array(target, dtype=float))
        assert off_axis_angle(moved) == pytest.approx(angle, abs=1e-12)
    with pytest.raises(ConfigError, match="training.centring=-1"):
        recipe("authors", {"training": {"centring": -1.0}})


def test_distance_weight_adds_the_extra_distance_term_and_logs_the_papers_return():
    """w != 1 is a named change of the task: (w - 1) R_t on top of the shaped reward, nothing else."""
    gamma, coef, weight = 0.9, 0.5, 3.0
    plain = DistanceShaping(DiscreteActions(ActiveTrackingEnv(EnvConfig(perception="projected"))), coef, gamma)
    weighted = DistanceShaping(DiscreteActions(ActiveTrackingEnv(EnvConfig(perception="projected"))), coef, gamma,
                               weight)
    plain.reset(seed=4)
    weighted.reset(seed=4)
    seen_distance = False
    for _ in range(60):
        _, r_plain, term, trunc, _ = plain.step(HOVER)
        _, r_weighted, _, _, info = weighted.step(HOVER)
        r_t = info["reward_terms"].distance
        seen_distance |= r_t > 0.1
        assert r_weighted - r_plain == pytest.approx((weight - 1.0) * r_t, abs=1e-12)
        if term or trunc:
            break
    assert seen_distance  # the term was really exercised, not zero throughout
    plain.close()
    weighted.close()
    with pytest.raises(ConfigError, match="training.distance_weight=-1"):
        recipe("authors", {"training": {"distance_weight": -1.0}})


def test_recipes_differ_only_in_how_they_optimise():
    paper, _ = recipe("paper", {})
    assert (paper.learning_rate, paper.batch_size, paper.ent_coef, paper.n_steps) == (1e-4, 256, 0.05, 1024)
    authors, training = recipe("authors", {})
    assert (authors.learning_rate, authors.batch_size, authors.ent_coef, authors.n_steps) == (3e-4, 64, 0.0, 2048)
    assert training.max_steps == 500 and training.shaping == 0
    assert recipe_names() == ["authors", "paper", "shaped"]  # the shipped files, found as package data
    _, tuned = recipe("shaped", {"training": {"shaping": 0.0}})
    assert tuned.shaping == 0 and tuned.max_steps == 1000
    with pytest.raises(ConfigError, match="--recipe 'fast' is invalid"):
        recipe("fast", {})
    with pytest.raises(ConfigError, match="training.shaping=-1"):
        recipe("shaped", {"training": {"shaping": -1.0}})


@pytest.fixture(scope="module")
def normalised_run(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("ppo_norm") / "run"
    args = parser().parse_args(["--out", str(out), "--steps", "1024", "--eval-every", "0", "--eval-episodes", "1",
                                "--eval-max-steps", "50", "--recipe", "shaped", "--no-tensorboard", "--quiet",
                                "--set", "sb3.n_steps=256", "--set", "sb3.n_epochs=1"])
    train(args)
    return out


def test_controller_applies_the_frozen_normalisation_exactly_as_the_training_env(normalised_run):
    """Same observation, same action: the card's statistics are VecNormalize's, in evaluation mode."""
    from stable_baselines3 import PPO

    setup = from_dict(TrainingSetup, load_yaml(normalised_run / "setup.yaml"), "setup")
    card = json.loads((normalised_run / "policy.json").read_text())
    selected = card["training"]["selection"]["selected"]["timesteps"]
    state = json.loads((normalised_run / "checkpoints" / f"ppo_{selected}_steps.json").read_text())["normalization"]
    venv = make_vec(dataclasses.replace(setup, n_envs=1), 0)
    restore_normalization(venv, state)
    venv.training = False
    model = PPO.load(normalised_run / "checkpoints" / f"ppo_{selected}_steps.zip", device="cpu")  # SB3's own
    ctl = PpoPolicy(PpoConfig(policy=str(normalised_run / "policy.pt")))
    env = ActiveTrackingEnv()
    obs, _ = env.reset(seed=2)
    rng = np.random.default_rng(0)
    for _ in range(60):
        x = venv.normalize_obs(obs)
        np.testing.assert_allclose(ctl.card.normalization.apply(obs), x, rtol=0, atol=2e-6)  # float32 vs float64
        assert ctl.action_index(obs) == int(model.predict(x, deterministic=True)[0])
        obs, _, term, trunc, _ = env.step(rng.uniform(-1, 1, 4))
        if term or trunc:
            obs, _ = env.reset(seed=3)
    env.close()
    venv.close()


def test_linear_lr_schedule_falls_from_the_rate_to_zero_and_bad_names_are_refused():
    """SB3 calls the rate with the progress remaining (1 at the first update, 0 at ``--steps``)."""
    rate = PpoHyperparameters(learning_rate=3e-4, lr_schedule="linear").sb3_kwargs()["learning_rate"]
    assert [rate(p) for p in (1.0, 0.5, 0.0)] == pytest.approx([3e-4, 1.5e-4, 0.0], abs=1e-12)
    assert PpoHyperparameters(learning_rate=3e-4).sb3_kwargs()["learning_rate"] == 3e-4
    with pytest.raises(ConfigError, match=r"sb3.lr_schedule='cosine' is invalid: allowed constant, linear"):
        PpoHyperparameters(lr_schedule="cosine")


def test_a_linear_schedule_run_updates_at_the_scheduled_rate(tmp_path):
    """Two rollouts of 512 steps in a 1024-step run: the first update runs at half the rate (SB3
    logs an update's rate with the next rollout), so the schedule reaches the optimiser."""
    import csv

    out = tmp_path / "run"
    train(parser().parse_args(["--out", str(out), "--steps", "1024", "--n-envs", "2", "--vec-env", "dummy",
                               "--eval-every", "0", "--eval-episodes", "1", "--eval-max-steps", "20",
                               "--no-tensorboard", "--quiet", "--set", "sb3.n_steps=256", "--set", "sb3.n_epochs=1",
                               "--set", "sb3.lr_schedule=linear"]))
    with (out / "progress_0" / "progress.csv").open() as f:
        logged = [float(r["train/learning_rate"]) for r in csv.DictReader(f) if r["train/learning_rate"]]
    assert logged == pytest.approx([1.5e-4], rel=1e-9)
    assert json.loads((out / "policy.json").read_text())["training"]["setup"]["sb3"]["lr_schedule"] == "linear"


class _Recorder(gym.Env):
    """Records the maneuvers it is reset with (the wrapper's logic, without a PyBullet world)."""

    observation_space = gym.spaces.Box(-1, 1, (1,))
    action_space = gym.spaces.Discrete(2)

    def __init__(self) -> None:
        self.maneuvers: list = []

    def reset(self, *, seed=None, options=None):
        self.maneuvers.append((options or {}).get("maneuver"))
        return np.zeros(1, dtype=np.float32), {}


def _amplitudes(seed: int, episodes: int, names=("nominal", "low_amp", "high_amp")) -> list[float]:
    env = MixedManeuvers(_Recorder(), names)
    env.reset(seed=seed)
    for _ in range(episodes - 1):
        env.reset()  # SB3's auto-resets carry no seed: the generator seeded first goes on
    return [m.amplitude for m in env.unwrapped.maneuvers]


def test_a_mix_draws_every_named_distribution_fixed_by_the_seed():
    amps = _amplitudes(3, 60)
    assert amps == _amplitudes(3, 60) and amps != _amplitudes(4, 60)
    # the three means are 1, 5 and 10 m with sd 1: every amplitude is within 3 sd of one of them,
    # and in 60 uniform draws each distribution appears (missing one has probability 3 (2/3)^60 < 1e-10)
    nearest = [min((1.0, 5.0, 10.0), key=lambda mean: abs(a - mean)) for a in amps]
    assert all(abs(a - m) <= 3.0 for a, m in zip(amps, nearest, strict=True))
    assert set(nearest) == {1.0, 5.0, 10.0}
    assert all(abs(a - 10.0) <= 3.0 for a in _amplitudes(3, 10, ("high_amp",)))


def test_a_named_maneuver_is_kept_and_a_bad_mix_is_refused():
    env = MixedManeuvers(_Recorder(), ("nominal",))
    given = SineManeuver(2.0, 0.1, "xy")
    env.reset(seed=0, options={"maneuver": given})
    assert env.unwrapped.maneuvers == [given]
    with pytest.raises(ConfigError, match="training.mix='nominal,medium'.*'medium' is not a distribution"):
        TrainingOptions(mix="nominal,medium")
    assert TrainingOptions(mix="nominal, high_amp").mix_names() == ("nominal", "high_amp")


def test_yz_fraction_sets_the_training_planes_and_the_default_leaves_the_task_draw():
    names, plane = TrainingOptions(yz_fraction=0.8).maneuver_draw("nominal")
    env = MixedManeuvers(_Recorder(), names, plane)
    env.reset(seed=2)
    for _ in range(399):
        env.reset()
    vertical = sum(m.plane == "yz" for m in env.unwrapped.maneuvers)
    # 400 draws at p = 0.8: sd 8 episodes, so 0.8 +- 0.06 is beyond 3 sd; the amplitudes stay nominal's
    assert abs(vertical / 400 - 0.8) <= 0.06
    assert all(abs(m.amplitude - 5.0) <= 3.0 for m in env.unwrapped.maneuvers)
    assert TrainingOptions().maneuver_draw("nominal") == ((), None)  # no wrapper: the env's own draw
    setup = TrainingSetup(recipe="authors", n_envs=1, vec_env="dummy", training=TrainingOptions(yz_fraction=0.8))
    venv = make_vec(setup, 0)
    wrapper = venv.envs[0].env
    while not isinstance(wrapper, MixedManeuvers):
        wrapper = wrapper.env
    assert wrapper.yz_fraction == 0.8 and [d.config.amp_mean for d in wrapper.distributions] == [5.0]
    venv.close()
    assert TrainingOptions(mix="low_amp").maneuver_draw("nominal") == (("low_amp",), None)
    with pytest.raises(ConfigError, match=r"training.yz_fraction=1.5 is invalid: allowed a number in \[0, 1\]"):
        TrainingOptions(yz_fraction=1.5)


def test_jitter_scale_widens_the_training_envs_box_errors_only():
    """Same seed, same draws: every box edge error of the training env is the fitted one times the
    scale (to float rounding, 1e-9 px), while selection evaluates on the fitted detector model."""
    setup = TrainingSetup(recipe="authors", training=TrainingOptions(jitter_scale=2.6))
    fitted = EnvConfig().sensing
    assert setup.training_env_config().sensing.jitter_px == pytest.approx(2.6 * fitted.jitter_px)
    assert setup.training_env_config().sensing.jitter_frac == pytest.approx(2.6 * fitted.jitter_frac)
    assert evaluation_config(setup.env_config()).sensing == fitted
    venv = make_vec(dataclasses.replace(setup, n_envs=1, vec_env="dummy"), 0)
    assert venv.envs[0].unwrapped.config.sensing == setup.training_env_config().sensing
    venv.close()
    wide, plain = ActiveTrackingEnv(setup.training_env_config()), ActiveTrackingEnv(setup.env_config())
    compared = 0
    for env in (wide, plain):
        env.reset(seed=5)
    for _ in range(40):
        (_, _, tw, rw, iw), (_, _, tp, rp, ip) = wide.step(np.zeros(4)), plain.step(np.zeros(4))
        true_box, bw, bp = ip["truth"].view.box, iw["measurement"].box, ip["measurement"].box
        if true_box is None or bw is None or bp is None:
            continue
        for edge in ("xmin", "ymin", "xmax", "ymax"):
            error_w = getattr(bw, edge) - getattr(true_box, edge)
            error_p = getattr(bp, edge) - getattr(true_box, edge)
            assert error_w == pytest.approx(2.6 * error_p, abs=1e-9)
        compared += 1
        if tw or rw or tp or rp:
            break
    wide.close()
    plain.close()
    assert compared >= 10  # the comparison really ran on detected frames
    with pytest.raises(ConfigError, match="training.jitter_scale=0.0 is invalid: allowed a number > 0"):
        TrainingOptions(jitter_scale=0.0)


def test_yaw_fraction_sets_the_turns_of_training_selection_and_the_card(monkeypatch):
    """One turn rate for the training envs, the selection's env and the card the controller reads;
    the paper's 30 deg/s (0.5 of the limit) stays the default."""
    setup = TrainingSetup(recipe="authors", n_envs=1, vec_env="dummy", training=TrainingOptions(yaw_fraction=1.0))
    venv = make_vec(setup, 0)
    wrapper = venv.envs[0].env
    while not isinstance(wrapper, DiscreteActions):
        wrapper = wrapper.env
    assert wrapper.commands[TURN_LEFT].tolist() == [0.0, 0.0, 0.0, 1.0]
    venv.close()
    assert setup.card({}, None).yaw_fraction == 1.0
    assert TrainingSetup(recipe="authors").card({}, None).yaw_fraction == 0.5
    seen: list[float] = []

    class Recording(DiscreteActions):
        def __init__(self, env, linear_fraction=1.0, yaw_fraction=0.5):
            seen.append(yaw_fraction)
            super().__init__(env, linear_fraction, yaw_fraction)

    monkeypatch.setattr(ppo_selection, "DiscreteActions", Recording)
    ppo_selection.evaluate(lambda obs: HOVER, evaluation_config(setup.env_config(), 2), [10000], yaw_fraction=1.0)
    assert seen == [1.0]
    with pytest.raises(ConfigError, match=r"training.yaw_fraction=0.0 is invalid: allowed a number in \(0, 1\]"):
        TrainingOptions(yaw_fraction=0.0)


def test_a_full_rate_turn_turns_the_chaser_twice_as_far():
    """20 steps of turn_left from the same start: the yaw-rate loop is linear below the limit, so
    the heading change doubles with the commanded rate; 5 % covers the loop's lag and the physics."""
    turned = []
    for fraction in (0.5, 1.0):
        env = DiscreteActions(ActiveTrackingEnv(EnvConfig(perception="projected")), yaw_fraction=fraction)
        _, info = env.reset(seed=3)
        start = info["measurement"].yaw
        for _ in range(20):
            _, _, _, _, info = env.step(TURN_LEFT)
        turned.append(math.remainder(info["measurement"].yaw - start, 2 * math.pi))
        env.close()
    assert turned[0] > 0.1
    assert turned[1] / turned[0] == pytest.approx(2.0, rel=0.05)


def test_desired_distance_moves_the_training_d_star_only():
    """The training envs' R_t and shaping aim at 6 m; the selection's env and its score keep the
    task's 8 m. On the same seed and actions the two envs fly the same states (d* enters the
    reward only), so R_t differs exactly as exp(-alpha_2 |d - d*|) with each d* (to 1e-12)."""
    setup = TrainingSetup(recipe="authors", n_envs=1, vec_env="dummy",
                          training=TrainingOptions(desired_distance=6.0, shaping=2.0))
    assert setup.training_env_config().scenario.desired_distance == 6.0
    assert evaluation_config(setup.env_config()).scenario.desired_distance == EnvConfig().scenario.desired_distance
    venv = make_vec(setup, 0)
    wrapper = venv.envs[0].env
    while not isinstance(wrapper, DistanceShaping):
        wrapper = wrapper.env
    assert wrapper.desired == 6.0  # the shaping's potential aims at the training d*
    venv.close()
    moved, task = ActiveTrackingEnv(setup.training_env_config()), ActiveTrackingEnv(setup.env_config())
    alpha = EnvConfig().reward.alpha_2
    for env in (moved, task):
        env.reset(seed=3)
    checked = 0
    for _ in range(40):
        (_, _, tm, rm, im), (_, _, tt, rt, it) = moved.step(np.zeros(4)), task.step(np.zeros(4))
        d = it["truth"].distance
        assert im["truth"].distance == d
        if it["reward_terms"].distance > 0:
            assert im["reward_terms"].distance == pytest.approx(math.exp(-alpha * abs(d - 6.0)), abs=1e-12)
            assert it["reward_terms"].distance == pytest.approx(math.exp(-alpha * abs(d - 8.0)), abs=1e-12)
            checked += 1
        if tm or rm or tt or rt:
            break
    moved.close()
    task.close()
    assert checked >= 10
    assert TrainingSetup(recipe="authors").training_env_config().scenario.desired_distance == 8.0
    with pytest.raises(ConfigError, match=r"training.desired_distance=-1.0 is invalid: allowed a number > 0"):
        TrainingOptions(desired_distance=-1.0)
