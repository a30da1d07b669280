"""One episode of one controller in the environment, with faults caught and recorded.

Controller code is plugin code: anything it raises while being built, reset or asked to act
(``SystemExit`` and ``KeyboardInterrupt`` included) fails its episode with the reason, and the study
goes on. Only ``StudyStopped`` (a real SIGINT/SIGTERM, ``studies.harness.stopping``) stops it.
"""

from __future__ import annotations

import math
import time
import traceback
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from controllers.base import ControllerContext, VelocityCommand
from controllers.registry import REFERENCE, make
from sim.bullet import pybullet
from sim.config import EnvConfig
from sim.env import ActiveTrackingEnv
from sim.maneuvers import Maneuver
from sim.privileged import PrivilegedController, privileged_state
from studies.harness.metrics import MetricError, episode_metrics, metric_names
from studies.harness.provenance import check_unchanged
from studies.harness.step_budget import StepBudgetError, check_step_budget, step_budget
from studies.harness.step_record import StepRecord
from studies.harness.stopping import StudyStopped, interrupts_handled


@dataclass(frozen=True)
class EpisodeTask:
    controller: str
    controller_config: Any  # the controller's typed config (a dict of overrides is accepted too)
    env_config: EnvConfig
    episode: int
    seed: int
    save_trajectory: bool = False
    maneuver: Maneuver | None = None  # fixed maneuver instead of a draw from the distribution
    step_budget_s: float = 1.0  # an act() running longer fails the episode ("hangs")
    files: tuple[tuple[str, str], ...] = ()  # (path, sha256) the study started with: checked per episode
    metrics: tuple[str, ...] = ()  # user metrics, module:function, computed after the built-in ones

    def __post_init__(self) -> None:
        check_step_budget(self.step_budget_s)


@dataclass
class EpisodeResult:
    controller: str
    episode: int
    seed: int
    maneuver: dict[str, Any]
    metrics: dict[str, float]
    termination: str
    failed: bool = False
    error: str = ""
    stats: dict[str, float] = field(default_factory=dict)
    trajectory: dict[str, np.ndarray] | None = None


WORKER_DIED = "WorkerDied"  # the error's prefix (its failure reason) for an episode whose process died
UNREADABLE_RESULT = "UnreadableResult"  # the prefix for one whose result did not unpickle in the study


def died(task: EpisodeTask, how: str, reason: str = WORKER_DIED) -> EpisodeResult:
    """The failed result of an episode whose process ended without one (``os._exit`` in plugin code,
    a crash in an extension, the OOM killer) or whose result could not be read back (``reason`` says
    which): no step of it is known, so its metrics are NaN but its length, 0 recorded steps; its
    maneuver is left unknown."""
    metrics = {name: math.nan for name in metric_names(task.metrics)}
    metrics["length"] = 0.0
    return EpisodeResult(task.controller, task.episode, task.seed, {}, metrics, "failed", failed=True,
                         error=f"{reason}: {how}"[:300])


_ENV_CACHE: dict[EnvConfig, ActiveTrackingEnv] = {}


def env_for(config: EnvConfig) -> ActiveTrackingEnv:
    """One env per config per process: building the PyBullet client and camera is not free (training
    rollouts share the cache with study episodes)."""
    env = _ENV_CACHE.get(config)
    if env is None or not env.world.is_connected():
        env = _ENV_CACHE[config] = ActiveTrackingEnv(config)
    return env


def _reset(task: EpisodeTask) -> tuple[ActiveTrackingEnv, dict[str, Any]]:
    """The cached env, reset for this episode; a dead PyBullet client gets a fresh env (once)."""
    for attempt in (0, 1):
        env = env_for(task.env_config)
        try:
            _, info = env.reset(seed=task.seed, options={"maneuver": task.maneuver} if task.maneuver else None)
            return env, info
        except pybullet.error:
            _ENV_CACHE.pop(task.env_config, None)
            if attempt:
                raise
    raise AssertionError("unreachable")


Observer = Callable[[ActiveTrackingEnv, dict[str, Any]], None]


def run_episode(task: EpisodeTask, observer: Observer | None = None) -> EpisodeResult:
    """One episode; ``observer(env, info)`` (optional, in-process only) sees every step, reset included,
    e.g. to grab the frame for a video."""
    check_unchanged(dict(task.files))
    env, info = _reset(task)
    sc = task.env_config.scenario
    assert env.maneuver is not None
    maneuver = env.maneuver.describe()
    record = StepRecord(env.intrinsics, env.limits.as_array(), task.save_trajectory, states=bool(task.metrics))
    record.add(info, env.t)
    if observer:
        observer(env, info)
    termination, error, stats = "max_steps", "", {}
    controller = None
    try:
        controller = make(task.controller, task.controller_config or None)
        controller.reset(ControllerContext(sc.dt, env.intrinsics, sc.desired_distance, env.limits, task.seed))
        m = info["measurement"]
        reference = None  # the truth goes to the registered reference alone, so no other plug-in can read it
        if task.controller == REFERENCE and isinstance(controller, PrivilegedController):
            reference = controller
        while True:
            if reference is not None:  # the truth, for a reference only; given before the clock starts
                reference.observe(privileged_state(info["truth"], env.maneuver, env.t, sc.dt, reference.lookahead))
            t0 = time.perf_counter()
            with step_budget(task.step_budget_s):
                cmd = controller.act(m)
            elapsed = time.perf_counter() - t0
            if elapsed > task.step_budget_s:
                raise StepBudgetError(f"act() took {elapsed:.3g} s, past the {task.step_budget_s:g} s step budget")
            record.act_ms.append(elapsed * 1e3)
            if not isinstance(cmd, VelocityCommand) or not cmd.is_finite():
                raise FloatingPointError(f"act() returned {cmd!r}; need a finite VelocityCommand")
            _, _, terminated, truncated, info = env.step(env.command_to_action(cmd))
            m = info["measurement"]
            record.add(info, env.t)
            if observer:
                observer(env, info)
            if terminated or truncated:
                termination = info["termination"]
                break
        stats = {str(k): float(v) for k, v in controller.stats().items()}  # numpy scalars -> JSON-ready
    except StudyStopped:
        raise
    except BaseException as exc:  # a faulty controller fails its episode, not the study
        if isinstance(exc, KeyboardInterrupt) and not interrupts_handled():
            raise  # a real Ctrl-C outside a study: nobody turned it into StudyStopped
        termination = "failed"
        error = f"{type(exc).__name__}: {exc}".replace("\n", " ")[:300]
        if not isinstance(exc, FloatingPointError | ValueError | StepBudgetError):
            error += " @ " + traceback.extract_tb(exc.__traceback__)[-1].name
    try:
        metrics = episode_metrics(record.record(sc.desired_distance, sc.dt, termination), task.metrics)
    except MetricError as exc:  # a user metric's fault fails its episode, as a controller's does
        metrics = episode_metrics(record.record(sc.desired_distance, sc.dt, termination))
        metrics |= {name: math.nan for name in metric_names(task.metrics) if name not in metrics}
        termination, error = "failed", f"MetricError: {exc}".replace("\n", " ")[:300]
    return EpisodeResult(task.controller, task.episode, task.seed, maneuver, metrics, termination,
                         failed=termination == "failed", error=error, stats=stats,
                         trajectory=record.arrays() if task.save_trajectory else None)
