"""How the PPO policy is trained: hyperparameters, the training env, vectorisation, the model card.

The paper's settings where it gives them (learning rate 1e-4, batch size 256, GAE lambda 0.95,
1.5e6 steps, nominal distribution, 500-step episodes); the authors' released code for the rest
(MLP [128, 128] for actor and critic, n_steps 1024, gamma 0.99, entropy coefficient 0.05);
SB3 defaults otherwise (10 epochs, clip 0.2).
"""

from __future__ import annotations

import dataclasses
import platform
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import gymnasium as gym
from stable_baselines3.common.env_util import make_vec_env
from stable_baselines3.common.vec_env import DummyVecEnv, SubprocVecEnv, VecEnv

from controllers.config import ConfigError, merge
from controllers.ppo import PolicyCard
from sim.config import EnvConfig
from sim.discrete import DiscreteActions
from sim.env import ActiveTrackingEnv
from sim.frontends import FRONT_ENDS

VEC_ENVS: dict[str, type[VecEnv]] = {"dummy": DummyVecEnv, "subproc": SubprocVecEnv}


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

    def __post_init__(self) -> None:
        for name in ("learning_rate", "gamma", "gae_lambda", "clip_range"):
            v = getattr(self, name)
            if not 0 < v <= 1:
                raise ConfigError(f"ppo.{name}={v} is invalid: allowed (0, 1]")
        for name in ("batch_size", "n_steps", "n_epochs"):
            if getattr(self, name) < 1:
                raise ConfigError(f"ppo.{name}={getattr(self, name)} is invalid: allowed >= 1")
        if self.ent_coef < 0:
            raise ConfigError(f"ppo.ent_coef={self.ent_coef} is invalid: allowed >= 0")
        if not self.net_arch or min(self.net_arch) < 1:
            raise ConfigError(f"ppo.net_arch={list(self.net_arch)} is invalid: allowed a list of widths >= 1")

    def sb3_kwargs(self) -> dict[str, Any]:
        arch = list(self.net_arch)
        return {"learning_rate": self.learning_rate, "batch_size": self.batch_size, "gae_lambda": self.gae_lambda,
                "n_steps": self.n_steps, "gamma": self.gamma, "ent_coef": self.ent_coef, "n_epochs": self.n_epochs,
                "clip_range": self.clip_range, "policy_kwargs": {"net_arch": {"pi": arch, "vf": arch}}}


@dataclass(frozen=True)
class TrainingSetup:
    """Everything a training run depends on besides the step count (so a resume can check it)."""

    perception: str = "projected"
    distribution: str = "nominal"
    max_steps: int = 500
    seed: int = 0
    n_envs: int = 4
    vec_env: str = "subproc"
    ppo: PpoHyperparameters = field(default_factory=PpoHyperparameters)
    env: dict[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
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
            scenario = dataclasses.replace(base.scenario, distribution=self.distribution, max_steps=self.max_steps)
            return dataclasses.replace(base, scenario=scenario, perception=self.perception)
        except ValueError as exc:
            raise ConfigError(str(exc)) from exc

    def card(self, training: dict[str, Any]) -> PolicyCard:
        return PolicyCard(self.env_config().observation, 1.0, 0.5, training)


def env_factory(config: EnvConfig) -> Callable[[], gym.Env]:
    """A picklable maker of one discrete-action training env (for SubprocVecEnv workers)."""
    return _EnvMaker(config)


class LeanInfo(gym.Wrapper):
    """Keeps only ``termination`` in ``info``: SB3's vec envs deep-copy (Dummy) or pickle (Subproc)
    every info, and the env's full one (measurement, truth, views) cost 0.3 ms a step to copy."""

    def reset(self, **kwargs: Any):
        obs, _ = self.env.reset(**kwargs)
        return obs, {}

    def step(self, action: Any):
        obs, reward, terminated, truncated, info = self.env.step(action)
        return obs, reward, terminated, truncated, {"termination": info["termination"]}


@dataclass(frozen=True)
class _EnvMaker:
    config: EnvConfig

    def __call__(self) -> gym.Env:
        return LeanInfo(DiscreteActions(ActiveTrackingEnv(self.config)))


def make_vec(setup: TrainingSetup, seed: int, n_envs: int | None = None, monitor_dir: str | None = None,
             append_monitor: bool = False) -> VecEnv:
    """``n_envs`` monitored envs, env ``i`` seeded ``seed + i`` (SB3's convention)."""
    n = n_envs or setup.n_envs
    cls = VEC_ENVS[setup.vec_env] if n > 1 else DummyVecEnv
    kwargs = {"start_method": "spawn"} if cls is SubprocVecEnv else None
    return make_vec_env(env_factory(setup.env_config()), n_envs=n, seed=seed, vec_env_cls=cls,
                        vec_env_kwargs=kwargs, monitor_dir=monitor_dir,
                        monitor_kwargs={"override_existing": not append_monitor})


def versions() -> dict[str, str]:
    import stable_baselines3
    import torch

    return {"python": platform.python_version(), "stable_baselines3": stable_baselines3.__version__,
            "torch": torch.__version__, "gymnasium": gym.__version__}

