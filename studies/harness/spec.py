"""What a study runs: controllers, scenario, episodes, seeds, and how to build each episode's env."""

from __future__ import annotations

import dataclasses
import os
from dataclasses import dataclass, field
from typing import Any

from controllers.typed_config import ConfigError, check_floats, merge, to_dict
from sim.config import EnvConfig
from sim.scenarios import distribution
from studies.harness.episode_log import SAVE_CHOICES
from studies.harness.executors import EXECUTORS, require_ray
from studies.harness.metrics import metric_names
from studies.harness.step_budget import check_step_budget

MAX_EPISODES = 100_000  # per controller: 1e5 x 100 s of flight is already weeks of compute


@dataclass(frozen=True)
class StudySpec:
    """A study: every controller flies episodes ``0..episodes-1``; episode i uses seed ``seed + i``.

    ``env`` holds nested overrides of ``EnvConfig`` (e.g. ``{"wind": {"enabled": False}}``);
    ``controller_config`` maps a controller name to overrides of its config.
    ``workers = 0`` means one per CPU core. ``metrics``: user metrics (``module:function``,
    ``studies.harness.metrics``) recorded beside the built-in ones.
    """

    controllers: tuple[str, ...] = ("pid",)
    distribution: str = "nominal"
    episodes: int = 25
    max_steps: int = 1000
    perception: str = "projected"  # the harness default; case_study.py defaults to yolo_kcf
    hardware: str = "none"  # perception compute profile (sim.compute); none = no latency
    seed: int = 0
    workers: int = 0
    env: dict[str, Any] = field(default_factory=dict)
    controller_config: dict[str, dict[str, Any]] = field(default_factory=dict)
    save_episodes: str = "none"  # per-step logs kept: none, worst, best (per controller) or all
    step_budget_s: float = 1.0  # an act() slower than this fails its episode (a hung controller)
    executor: str = "local"  # or "ray"
    ray_address: str | None = None  # an existing Ray cluster (executor "ray")
    metrics: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        if not self.controllers:
            raise ConfigError("controllers is empty: name at least one, e.g. pid")
        if len(set(self.controllers)) != len(self.controllers):
            raise ConfigError(f"controllers {list(self.controllers)} repeat a name")
        if not 1 <= self.episodes <= MAX_EPISODES:
            raise ConfigError(f"episodes={self.episodes} is invalid: allowed 1 to {MAX_EPISODES}")
        if self.max_steps < 1:
            raise ConfigError(f"max_steps={self.max_steps} is invalid: allowed >= 1")
        if self.workers < 0:
            raise ConfigError(f"workers={self.workers} is invalid: allowed >= 0 (0 = one per core)")
        if self.seed < 0:
            raise ConfigError(f"seed={self.seed} is invalid: allowed >= 0")
        distribution(self.distribution)
        metric_names(self.metrics)
        check_step_budget(self.step_budget_s)
        check_floats(self)  # after the budget's own check, whose message names --step-budget
        if self.executor not in EXECUTORS:
            raise ConfigError(f"executor={self.executor!r} is invalid: allowed {', '.join(EXECUTORS)}")
        if self.ray_address and self.executor != "ray":
            raise ConfigError("ray_address needs executor 'ray'")
        if self.executor == "ray":
            require_ray()
        if self.save_episodes not in SAVE_CHOICES:
            raise ConfigError(f"save_episodes={self.save_episodes!r} is invalid: allowed {', '.join(SAVE_CHOICES)}")
        unknown = sorted(set(self.controller_config) - set(self.controllers))
        if unknown:
            raise ConfigError(f"configuration given for {unknown[0]!r}, which is not among the "
                              f"study's controllers {', '.join(self.controllers)}")
        object.__setattr__(self, "_env", self._build_env_config())  # built once, validated once

    def fingerprint(self) -> dict[str, Any]:
        """What the results depend on: everything but where and how many processes run them."""
        d = to_dict(self)
        for key in ("workers", "executor", "ray_address"):
            d.pop(key)
        return d

    @property
    def worker_count(self) -> int:
        return self.workers or os.cpu_count() or 1

    def env_config(self) -> EnvConfig:
        """The environment configuration every episode of the study runs with (built once)."""
        return self._env  # type: ignore[attr-defined]

    def _build_env_config(self) -> EnvConfig:
        """The distribution, step limit, perception front-end and compute profile are the study's own
        fields (each a command-line flag); setting them again through ``env`` overrides is refused
        rather than silently overwritten."""
        scenario = self.env.get("scenario", {}) if isinstance(self.env.get("scenario", {}), dict) else {}
        for key, flag in (("distribution", "--dist"), ("max_steps", "--max-steps")):
            if key in scenario:
                raise ConfigError(f"env.scenario.{key} is set by the study: use {flag} instead")
        for key in ("perception", "hardware"):
            if key in self.env:
                raise ConfigError(f"env.{key} is set by the study: use --{key} instead")
        base = merge(EnvConfig(), self.env, "env") if self.env else EnvConfig()
        scenario = dataclasses.replace(base.scenario, distribution=self.distribution, max_steps=self.max_steps)
        try:
            return dataclasses.replace(base, scenario=scenario, perception=self.perception, hardware=self.hardware)
        except ValueError as exc:
            raise ConfigError(str(exc)) from exc
