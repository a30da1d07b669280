"""One episode run exactly as a study runs it, keeping its per-step log (``studies/episode.py``).

A study's episode i ran with seed SEED+i; replaying that seed with the study's controller,
distribution, perception and step limit gives the same episode.
"""

from __future__ import annotations

from typing import Any

from sim.frontends import check_front_end
from studies.harness import episode_log
from studies.harness.rollout import EpisodeTask, Observer, run_episode
from studies.harness.spec import StudySpec


def replay(controller: str, distribution: str, seed: int, perception: str, max_steps: int,
           overrides: dict[str, Any] | None = None, observer: Observer | None = None,
           step_budget_s: float = 1.0, hardware: str = "none") -> episode_log.EpisodeLog:
    """The episode's log; ``observer(env, info)`` sees every step (a video writer, say)."""
    overrides = dict(overrides or {})
    env_overrides = overrides.pop("env", {})
    spec = StudySpec(controllers=(controller,), distribution=distribution, episodes=1, max_steps=max_steps,
                     perception=perception, hardware=hardware, seed=seed, workers=1, env=env_overrides,
                     controller_config=overrides, step_budget_s=step_budget_s)
    env_config = spec.env_config()
    check_front_end(env_config.perception, env_config.detector)
    task = EpisodeTask(controller, overrides.get(controller, {}), env_config, 0, seed, save_trajectory=True,
                       step_budget_s=step_budget_s)
    return episode_log.from_result(run_episode(task, observer=observer), env_config)
