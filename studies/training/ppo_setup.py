"""How the PPO policy is trained: recipes, hyperparameters, the training env, vectorisation, the card.

The task is the paper's and never changes with the recipe: its observation, 13 actions and
reward ``R_a + R_t + R_c`` (the evaluation reward). A recipe says how to optimise it:

- ``paper``: the paper's text (learning rate 1e-4, batch size 256, GAE lambda 0.95, nominal,
  500-step episodes) and the authors' released code for the rest (MLP [128, 128], n_steps 1024,
  gamma 0.99, entropy coefficient 0.05); SB3 defaults otherwise (10 epochs, clip 0.2).
- ``authors`` (the default, and the shipped policy's): what the authors' run actually used: their
  script logs the dict above but never passes it to ``PPO()``, so SB3's defaults (lr 3e-4,
  n_steps 2048, batch 64, ent_coef 0). It learns; ``paper`` barely moves (README).
- ``shaped``: ``authors`` plus training-only help, measured against it on the same seed (README):
  1000-step episodes (as long as the evaluation's), potential-based distance shaping
  ``F = gamma Phi(s') - Phi(s)``, ``Phi = -shaping |d - d*|`` (Ng et al. 1999: the optimal policy
  is unchanged), and SB3's ``VecNormalize`` on observations and rewards (the observation
  statistics are frozen into the model card and applied by the controller). It did not track
  closer, so it is not the default.

Any recipe takes ``sb3.lr_schedule=linear``: the learning rate falls linearly to 0 at the run's
last step (``--steps``), a training-only change tried because the held-out evaluations swing
between checkpoints under a constant rate; it did not steady them (README).
"""

from __future__ import annotations

import dataclasses
import json
import math
import platform
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, cast

import gymnasium as gym
import numpy as np
from stable_baselines3.common.env_util import make_vec_env
from stable_baselines3.common.running_mean_std import RunningMeanStd
from stable_baselines3.common.utils import LinearSchedule
from stable_baselines3.common.vec_env import DummyVecEnv, SubprocVecEnv, VecEnv, VecNormalize

from controllers.actions import PAPER_YAW_FRACTION
from controllers.policy_file import read_state_dict
from controllers.ppo import ObservationNormalization, PolicyCard, read_card
from controllers.typed_config import ConfigError, check_floats, from_dict, load_yaml, merge
from sim.config import EnvConfig
from sim.discrete import DiscreteActions
from sim.env import ActiveTrackingEnv, Truth
from sim.frontends import FRONT_ENDS
from sim.scenarios import distribution, shipped
from sim.targets.sine import SineManeuver
from studies.training.ppo_recipes import VEC_ENV_NAMES, recipe_sections

ROOT = Path(__file__).resolve().parents[2]  # the folder a run's --init path is relative to
LR_SCHEDULES = ("constant", "linear")
VEC_ENVS: dict[str, type[DummyVecEnv] | type[SubprocVecEnv]] = dict(
    zip(VEC_ENV_NAMES, (DummyVecEnv, SubprocVecEnv), strict=True))


@dataclass(frozen=True)
class PpoHyperparameters:
    learning_rate: float = 1e-4
    batch_size: int = 256
    gae_lambda: float = 0.95
    n_steps: int = 1024
    gamma: float = 0.99
    ent_coef: float = 0.05
    n_epochs: int = 10
    clip_range: float = 0.2
    net_arch: tuple[int, ...] = (128, 128)
    target_kl: float = 0.0  # 0: no early stop of an update on the KL divergence
    lr_schedule: str = "constant"  # "linear": from learning_rate down to 0 at the run's last step

    def __post_init__(self) -> None:
        check_floats(self)
        if self.lr_schedule not in LR_SCHEDULES:
            raise ConfigError(f"sb3.lr_schedule={self.lr_schedule!r} is invalid: allowed {', '.join(LR_SCHEDULES)}")
        for name in ("learning_rate", "gamma", "gae_lambda", "clip_range"):
            v = getattr(self, name)
            if not 0 < v <= 1:
                raise ConfigError(f"sb3.{name}={v} is invalid: allowed (0, 1]")
        for name in ("batch_size", "n_steps", "n_epochs"):
            if getattr(self, name) < 1:
                raise ConfigError(f"sb3.{name}={getattr(self, name)} is invalid: allowed >= 1")
        for name in ("ent_coef", "target_kl"):
            if getattr(self, name) < 0:
                raise ConfigError(f"sb3.{name}={getattr(self, name)} is invalid: allowed >= 0")
        if not self.net_arch or min(self.net_arch) < 1:
            raise ConfigError(f"sb3.net_arch={list(self.net_arch)} is invalid: allowed a list of widths >= 1")

    def sb3_kwargs(self) -> dict[str, Any]:
        arch = list(self.net_arch)
        rate: float | LinearSchedule = self.learning_rate
        if self.lr_schedule == "linear":
            rate = LinearSchedule(self.learning_rate, 0.0, 1.0)
        return {"learning_rate": rate, "batch_size": self.batch_size, "gae_lambda": self.gae_lambda,
                "n_steps": self.n_steps, "gamma": self.gamma, "ent_coef": self.ent_coef, "n_epochs": self.n_epochs,
                "clip_range": self.clip_range, "target_kl": self.target_kl or None,
                "policy_kwargs": {"net_arch": {"pi": arch, "vf": arch}}}


@dataclass(frozen=True)
class TrainingOptions:
    """Training help, and three named deviations from the paper's task (``distance_weight``, ``yaw_fraction``,
    ``desired_distance``).

    ``max_steps``: training episode length (the paper 500, evaluation 1000). ``shaping``: the
    potential-based distance shaping coefficient per metre (0: the paper's reward only).
    ``centring``: a second potential-based term per radian, ``Phi_c = -centring theta`` with
    ``theta`` the true line of sight's angle off the optical axis (0: none); like the distance
    shaping it keeps the paper's optimal policies, and rewards each step that turns the camera toward
    the target, also while it is out of view.
    ``distance_weight``: the weight of the paper's distance term ``R_t`` in the training reward
    (1: the paper's). Unlike shaping it changes which policy is optimal: a named deviation, an
    ablation against the faithful reward, and the evaluation reward stays the paper's.
    ``normalize_observation`` / ``normalize_reward``: SB3's ``VecNormalize``. ``mix``: comma-separated
    maneuver distributions (``sim.maneuvers``), one drawn uniformly per training episode (empty: the
    run's ``--distribution`` only); a curriculum of distributions that touches training only, since
    selection and the case studies fly their own. ``yz_fraction``: the probability that a training
    episode's sine is vertical (the task's draw is 50/50); a curriculum of maneuvers that touches
    training only, for a policy that loses most of its targets in the vertical plane.
    ``jitter_scale``: the training envs' detector box jitter (``sensing.jitter_px`` and
    ``jitter_frac``) times this, so a policy trained on YOLO-like boxes meets the noisier boxes of
    YOLO-KCF in training; selection and the studies keep the fitted model.
    ``yaw_fraction``: the turn rate of the action table's turning actions, in units of the yaw-rate
    limit (0.5: the paper's 30 deg/s). Unlike everything above it changes the actions themselves,
    so it is carried by the policy's card: selection, confirmation and the studies fly the table
    the policy was trained with. A named deviation, for a policy that loses sideways targets which
    sweep across the view faster than 30 deg/s; the other controllers turn at up to the limit.
    ``desired_distance``: the d* of the training envs' ``R_t`` and distance shaping, in metres (0:
    the task's, 8 m). A named deviation that changes the training task only, for a policy that
    settles behind d* on moving targets; selection, confirmation and the studies keep the task's d*."""

    max_steps: int = 500
    shaping: float = 0.0
    centring: float = 0.0
    distance_weight: float = 1.0
    normalize_observation: bool = False
    normalize_reward: bool = False
    mix: str = ""
    yz_fraction: float = 0.5
    jitter_scale: float = 1.0
    yaw_fraction: float = PAPER_YAW_FRACTION
    desired_distance: float = 0.0

    def __post_init__(self) -> None:
        check_floats(self)
        if not (math.isfinite(self.desired_distance) and self.desired_distance >= 0):
            raise ConfigError(f"training.desired_distance={self.desired_distance} is invalid: allowed a number "
                              f"> 0 (metres), or 0 for the task's d*")
        if not (math.isfinite(self.yaw_fraction) and 0 < self.yaw_fraction <= 1):
            raise ConfigError(f"training.yaw_fraction={self.yaw_fraction} is invalid: allowed a number in (0, 1]")
        if not (math.isfinite(self.jitter_scale) and self.jitter_scale > 0):
            raise ConfigError(f"training.jitter_scale={self.jitter_scale} is invalid: allowed a number > 0")
        if self.max_steps < 1:
            raise ConfigError(f"training.max_steps={self.max_steps} is invalid: allowed >= 1")
        if not (math.isfinite(self.shaping) and self.shaping >= 0):
            raise ConfigError(f"training.shaping={self.shaping} is invalid: allowed a number >= 0")
        if not (math.isfinite(self.centring) and self.centring >= 0):
            raise ConfigError(f"training.centring={self.centring} is invalid: allowed a number >= 0")
        if not (math.isfinite(self.distance_weight) and self.distance_weight >= 0):
            raise ConfigError(f"training.distance_weight={self.distance_weight} is invalid: allowed a number >= 0")
        if not (math.isfinite(self.yz_fraction) and 0 <= self.yz_fraction <= 1):
            raise ConfigError(f"training.yz_fraction={self.yz_fraction} is invalid: allowed a number in [0, 1]")
        if self.mix:
            for name in self.mix_names():
                if name not in shipped():
                    raise ConfigError(f"training.mix={self.mix!r} is invalid: {name!r} is not a distribution; "
                                      f"allowed comma-separated {', '.join(shipped())}")

    def mix_names(self) -> tuple[str, ...]:
        return tuple(n.strip() for n in self.mix.split(",")) if self.mix else ()

    def maneuver_draw(self, distribution_name: str) -> tuple[tuple[str, ...], float | None]:
        """The training envs' maneuver curriculum, ``(names, yz_fraction)`` for ``MixedManeuvers``:
        no names when training flies the run's own distribution with the task's plane draw."""
        plane = None if self.yz_fraction == 0.5 else self.yz_fraction
        if self.mix_names():
            return self.mix_names(), plane
        return ((distribution_name,), plane) if plane is not None else ((), None)




def recipe(name: str, overrides: dict[str, Any]) -> tuple[PpoHyperparameters, TrainingOptions]:
    """The named recipe with ``{"sb3": {...}, "training": {...}}`` overrides on top (``sb3``: SB3's PPO
    hyperparameters; in a study, ``ppo.*`` is the controller's config, a different thing)."""
    base = recipe_sections(name)
    sb3 = merge(PpoHyperparameters(**base["sb3"]), overrides.get("sb3", {}), "sb3")
    training = merge(TrainingOptions(**base["training"]), overrides.get("training", {}), "training")
    return sb3, training


def load_setup(folder: Path) -> TrainingSetup:
    """A run folder's ``setup.yaml`` (a folder written before ``ppo:`` was renamed ``sb3:`` reads too)."""
    path = folder / "setup.yaml"
    if not path.is_file():
        raise ConfigError(f"{folder} is not a training run folder: its setup.yaml is missing")
    data = load_yaml(path)
    if "ppo" in data and "sb3" not in data:
        data["sb3"] = data.pop("ppo")
    return from_dict(TrainingSetup, data, "setup")


@dataclass(frozen=True)
class TrainingSetup:
    """Everything a training run depends on besides the step count (so a resume can check it)."""

    perception: str = "projected"
    distribution: str = "nominal"
    seed: int = 0
    n_envs: int = 4
    vec_env: str = "subproc"
    recipe: str = "paper"
    sb3: PpoHyperparameters = field(default_factory=PpoHyperparameters)
    training: TrainingOptions = field(default_factory=TrainingOptions)
    env: dict[str, Any] = field(default_factory=dict)
    init: str = ""  # a policy (.pt state dict or SB3 .zip) whose tensors start the run: a fine-tune
    init_sha256: str = ""  # of that file, so the run names exactly what it started from

    def __post_init__(self) -> None:
        check_floats(self)
        if bool(self.init) != bool(self.init_sha256):
            raise ConfigError("init and init_sha256 go together: give --init PATH and the trainer records its hash")
        if self.init and self.training.normalize_observation:
            raise ConfigError(f"--init {self.init} with training.normalize_observation=true is invalid: the start "
                              f"never saw normalised observations; allowed --init with it false")
        if self.perception not in FRONT_ENDS:
            raise ConfigError(f"--perception {self.perception!r} is invalid: allowed {', '.join(FRONT_ENDS)}")
        if self.vec_env not in VEC_ENVS:
            raise ConfigError(f"--vec-env {self.vec_env!r} is invalid: allowed {', '.join(VEC_ENVS)}")
        if self.n_envs < 1:
            raise ConfigError(f"--n-envs {self.n_envs} is invalid: allowed >= 1")
        if self.seed < 0:
            raise ConfigError(f"--seed {self.seed} is invalid: allowed >= 0")
        for key in ("perception",):
            if key in self.env:
                raise ConfigError(f"env.{key} is set by the trainer: use --{key} instead")
        self.env_config()

    def env_config(self) -> EnvConfig:
        base = merge(EnvConfig(), self.env, "env") if self.env else EnvConfig()
        try:
            scenario = dataclasses.replace(base.scenario, distribution=self.distribution,
                                           max_steps=self.training.max_steps)
            return dataclasses.replace(base, scenario=scenario, perception=self.perception)
        except ValueError as exc:
            raise ConfigError(str(exc)) from exc

    def training_env_config(self) -> EnvConfig:
        """The training envs' config: ``env_config()`` with the training-only sensing and d* changes."""
        config = self.env_config()
        if self.training.desired_distance:
            scenario = dataclasses.replace(config.scenario, desired_distance=self.training.desired_distance)
            config = dataclasses.replace(config, scenario=scenario)
        scale = self.training.jitter_scale
        if scale == 1.0:
            return config
        sensing = dataclasses.replace(config.sensing, jitter_px=config.sensing.jitter_px * scale,
                                      jitter_frac=config.sensing.jitter_frac * scale)
        return dataclasses.replace(config, sensing=sensing)

    def card(self, training: dict[str, Any], normalization: ObservationNormalization | None) -> PolicyCard:
        return PolicyCard(self.env_config().observation, 1.0, self.training.yaw_fraction, training, normalization)


def initial_weights(model: Any, path: Path) -> None:
    """Start ``model`` (an SB3 PPO of this setup) from the actor-critic tensors in ``path``, read as
    tensors only; a file of another network or observation is refused with its mismatched keys, and
    one whose card or checkpoint JSON records an observation normalisation is refused too."""
    beside = path.with_suffix(".json")
    if beside.is_file() and json.loads(beside.read_text()).get("normalization"):
        raise ConfigError(f"--init {path} was trained on normalised observations ({beside}): allowed a policy "
                          f"without them, since a new run's VecNormalize would start its statistics over")
    state = read_state_dict(path)
    own = model.policy.state_dict()
    missing, extra = sorted(set(own) - set(state)), sorted(set(state) - set(own))
    shapes = sorted(k for k in set(own) & set(state) if tuple(own[k].shape) != tuple(state[k].shape))
    if missing or extra or shapes:
        raise ConfigError(f"--init {path} does not fit this run's network: missing {missing[:3]}, unexpected "
                          f"{extra[:3]}, other shapes {shapes[:3]}; allowed a policy of the same sb3.net_arch "
                          f"and observation")
    model.policy.load_state_dict(state, strict=True)


def env_factory(config: EnvConfig, shaping: float = 0.0, gamma: float = 0.99,
                distance_weight: float = 1.0, mix: tuple[str, ...] = (),
                yz_fraction: float | None = None, centring: float = 0.0,
                yaw_fraction: float = PAPER_YAW_FRACTION) -> Callable[[], gym.Env]:
    """A picklable maker of one discrete-action training env (for SubprocVecEnv workers)."""
    return _EnvMaker(config, shaping, gamma, distance_weight, mix, yz_fraction, centring, yaw_fraction)


class MixedManeuvers(gym.Wrapper):
    """Each episode's maneuver from one of ``names`` (uniformly), drawn by a generator seeded at the
    first seeded reset, so a training env's sequence of episodes is fixed by its seed; a reset that
    names its own maneuver keeps it. With ``yz_fraction`` the plane is drawn again from the same
    generator, vertical with that probability."""

    MIX_STREAM = 7_919  # separates this generator from the env's own streams of the same seed

    def __init__(self, env: gym.Env, names: Sequence[str], yz_fraction: float | None = None) -> None:
        super().__init__(env)
        self.distributions = [distribution(n) for n in names]
        self.yz_fraction = yz_fraction
        self._rng = np.random.default_rng(self.MIX_STREAM)

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        if seed is not None:
            self._rng = np.random.default_rng([int(seed), self.MIX_STREAM])
        options = dict(options or {})
        if "maneuver" not in options:
            chosen = self.distributions[int(self._rng.integers(len(self.distributions)))]
            maneuver = chosen.sample(self._rng)
            if self.yz_fraction is not None and isinstance(maneuver, SineManeuver):  # a plane to draw
                vertical = self._rng.uniform() < self.yz_fraction
                maneuver = dataclasses.replace(maneuver, plane="yz" if vertical else "xy")
            options["maneuver"] = maneuver
        return self.env.reset(seed=seed, options=options)


def off_axis_angle(truth: Truth) -> float:
    """The true line of sight's angle off the camera's optical axis, radians in [0, pi]."""
    v = truth.camera_rotation.T @ (truth.target_position - truth.camera_position)
    return math.atan2(math.hypot(v[0], v[1]), v[2])


class DistanceShaping(gym.Wrapper):
    """Adds ``gamma Phi(s') - Phi(s)`` with ``Phi = -coef |d - d*| - centring theta`` (true distance,
    true off-axis angle: ``off_axis_angle``), and ``Phi = 0`` at a terminal state, so the shaped
    task has the paper's optimal policies (Ng et al. 1999); a time-limit truncation is not terminal
    (SB3 bootstraps there). With ``distance_weight`` w != 1
    it also adds ``(w - 1) R_t``, which is not shaping: it changes the task (see ``TrainingOptions``).
    ``info["task_return"]`` at the episode's end is its return under the paper's reward alone, for
    the learning curves."""

    def __init__(self, env: gym.Env, coef: float, gamma: float, distance_weight: float = 1.0,
                 centring: float = 0.0) -> None:
        super().__init__(env)
        self.coef, self.gamma, self.extra_distance = coef, gamma, distance_weight - 1.0
        self.centring = centring
        self.desired = cast(ActiveTrackingEnv, env.unwrapped).config.scenario.desired_distance

    def _potential(self, info: dict[str, Any]) -> float:
        truth = info["truth"]
        phi = -self.coef * abs(truth.distance - self.desired)
        return phi - self.centring * off_axis_angle(truth) if self.centring else phi

    def reset(self, **kwargs: Any):
        obs, info = self.env.reset(**kwargs)
        self._phi, self._return = self._potential(info), 0.0
        return obs, info

    def step(self, action: Any):
        obs, reward, terminated, truncated, info = self.env.step(action)
        self._return += float(reward)
        phi = 0.0 if terminated else self._potential(info)
        shaped = float(reward) + self.gamma * phi - self._phi
        if self.extra_distance:
            shaped += self.extra_distance * info["reward_terms"].distance
        self._phi = phi
        if terminated or truncated:
            info["task_return"] = self._return
        return obs, shaped, terminated, truncated, info


class LeanInfo(gym.Wrapper):
    """Keeps only ``termination`` in ``info``: SB3's vec envs deep-copy (Dummy) or pickle (Subproc)
    every info, and the env's full one (measurement, truth, views) cost 0.3 ms a step to copy."""

    def reset(self, **kwargs: Any):
        obs, _ = self.env.reset(**kwargs)
        return obs, {}

    def step(self, action: Any):
        obs, reward, terminated, truncated, info = self.env.step(action)
        lean = {"termination": info["termination"]}
        if "task_return" in info:
            lean["task_return"] = info["task_return"]
        return obs, reward, terminated, truncated, lean


@dataclass(frozen=True)
class _EnvMaker:
    config: EnvConfig
    shaping: float = 0.0
    gamma: float = 0.99
    distance_weight: float = 1.0
    mix: tuple[str, ...] = ()
    yz_fraction: float | None = None
    centring: float = 0.0
    yaw_fraction: float = PAPER_YAW_FRACTION

    def __call__(self) -> gym.Env:
        env: gym.Env = DiscreteActions(ActiveTrackingEnv(self.config), yaw_fraction=self.yaw_fraction)
        if self.mix:
            env = MixedManeuvers(env, self.mix, self.yz_fraction)
        if self.shaping > 0 or self.centring > 0 or self.distance_weight != 1.0:
            env = DistanceShaping(env, self.shaping, self.gamma, self.distance_weight, self.centring)
        return LeanInfo(env)


def make_vec(setup: TrainingSetup, seed: int, n_envs: int | None = None, monitor_dir: str | None = None,
             append_monitor: bool = False) -> VecEnv:
    """``n_envs`` monitored training envs, env ``i`` seeded ``seed + i`` (SB3's convention), under
    ``VecNormalize`` when the recipe asks for it."""
    n = n_envs or setup.n_envs
    cls: type[DummyVecEnv] | type[SubprocVecEnv] = VEC_ENVS[setup.vec_env] if n > 1 else DummyVecEnv
    kwargs = {"start_method": "spawn"} if cls is SubprocVecEnv else None
    t = setup.training
    names, yz_fraction = t.maneuver_draw(setup.distribution)
    maker = env_factory(setup.training_env_config(), t.shaping, setup.sb3.gamma, t.distance_weight, names,
                        yz_fraction, t.centring, t.yaw_fraction)
    venv = make_vec_env(maker, n_envs=n, seed=seed, vec_env_cls=cls, vec_env_kwargs=kwargs,
                        monitor_dir=monitor_dir, monitor_kwargs={"override_existing": not append_monitor})
    if t.normalize_observation or t.normalize_reward:
        venv = VecNormalize(venv, norm_obs=t.normalize_observation, norm_reward=t.normalize_reward,
                            gamma=setup.sb3.gamma)
    return venv


def frozen_normalization(venv: VecEnv) -> ObservationNormalization | None:
    """The observation statistics of a ``VecNormalize`` as plain numbers (None without one)."""
    if not isinstance(venv, VecNormalize) or not venv.norm_obs:
        return None
    rms = cast(RunningMeanStd, venv.obs_rms)  # a Box observation: one running mean, not a dict
    return ObservationNormalization(tuple(float(v) for v in rms.mean), tuple(float(v) for v in rms.var),
                                    float(venv.epsilon), float(venv.clip_obs))


def normalization_state(venv: VecEnv) -> dict[str, Any] | None:
    """Everything a resume needs of a ``VecNormalize``, as JSON (no pickle)."""
    if not isinstance(venv, VecNormalize):
        return None
    state: dict[str, Any] = {name: {"mean": rms.mean.tolist(), "var": rms.var.tolist(), "count": float(rms.count)}
                             for name, rms in (("obs", cast(RunningMeanStd, venv.obs_rms)), ("ret", venv.ret_rms))}
    return {**state, "normalize_observation": bool(venv.norm_obs), "epsilon": float(venv.epsilon),
            "clip": float(venv.clip_obs)}


def restore_normalization(venv: VecEnv, state: dict[str, Any] | None) -> None:
    if not isinstance(venv, VecNormalize) or state is None:
        return
    for name, rms in (("obs", cast(RunningMeanStd, venv.obs_rms)), ("ret", venv.ret_rms)):
        rms.mean = np.asarray(state[name]["mean"], dtype=np.float64).reshape(rms.mean.shape)
        rms.var = np.asarray(state[name]["var"], dtype=np.float64).reshape(rms.var.shape)
        rms.count = float(state[name]["count"])


def start_card(setup: TrainingSetup) -> PolicyCard | None:
    """The card beside a fine-tune's ``--init`` file (None for a fresh run or a start without one)."""
    if not setup.init:
        return None
    beside = (ROOT / setup.init).with_suffix(".json")
    return read_card(beside) if beside.is_file() else None


def checkpoint_path(out: Path, timesteps: int) -> Path:
    """Where ``train_ppo.py --out OUT`` keeps the checkpoint of ``timesteps``."""
    return out / "checkpoints" / f"ppo_{timesteps}_steps.zip"


def checkpoint_normalization(checkpoint: Path) -> ObservationNormalization | None:
    """The frozen observation normalisation saved beside a checkpoint (None without one)."""
    state = json.loads(checkpoint.with_suffix(".json").read_text())["normalization"]
    if state is None or not state["normalize_observation"]:
        return None
    return ObservationNormalization(tuple(state["obs"]["mean"]), tuple(state["obs"]["var"]), state["epsilon"],
                                    state["clip"])


def versions() -> dict[str, str]:
    import stable_baselines3
    import torch

    return {"python": platform.python_version(), "stable_baselines3": stable_baselines3.__version__,
            "torch": torch.__version__, "gymnasium": gym.__version__}

