"""``run_study``: paired episodes of several controllers, in a local process pool, then the outputs."""

from __future__ import annotations

import multiprocessing
from collections.abc import Iterator
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from tqdm import tqdm

from controllers.config import to_dict
from controllers.registry import make, resolve
from studies import episode_log
from studies.plots import box_plot
from studies.results import summarize, write_outputs
from studies.rollout import EpisodeResult, EpisodeTask, run_episode
from studies.spec import StudySpec


@dataclass
class Results:
    spec: StudySpec
    episodes: list[EpisodeResult]
    summary: dict[str, Any]
    paths: dict[str, Path]

    def of(self, controller: str) -> list[EpisodeResult]:
        return [r for r in self.episodes if r.controller == controller]


def tasks(spec: StudySpec) -> list[EpisodeTask]:
    env_config = spec.env_config()
    return [
        EpisodeTask(name, spec.controller_config.get(name, {}), env_config, i, spec.seed + i,
                    spec.save_episodes != "none")
        for i in range(spec.episodes) for name in spec.controllers
    ]


def _execute(todo: list[EpisodeTask], workers: int) -> Iterator[EpisodeResult]:
    if workers <= 1 or len(todo) <= 1:
        for task in todo:
            yield run_episode(task)
        return
    ctx = multiprocessing.get_context("spawn")
    with ProcessPoolExecutor(max_workers=min(workers, len(todo)), mp_context=ctx) as pool:
        futures = [pool.submit(run_episode, t) for t in todo]
        for fut in as_completed(futures):
            yield fut.result()


def controller_configs(spec: StudySpec) -> dict[str, Any]:
    """The full config of each controller, defaults with the study's overrides (validated here)."""
    out = {}
    for name in spec.controllers:
        cls = resolve(name)
        ctl = make(name, spec.controller_config.get(name) or None)
        out[name] = {"class": f"{cls.__module__}:{cls.__qualname__}", "config": to_dict(ctl.config)}
    return out


def run_study(spec: StudySpec, out: str | Path | None = None, progress: bool = True,
              plots: bool = True) -> Results:
    """Run every (episode, controller) pair; results are independent of the worker count."""
    configs = controller_configs(spec)
    todo = tasks(spec)
    results: list[EpisodeResult] = []
    bar = tqdm(total=len(todo), desc="episodes", unit="ep", disable=not progress, dynamic_ncols=True)
    for res in _execute(todo, spec.worker_count):
        results.append(res)
        bar.update()
        bar.set_postfix_str(f"{res.controller} ep{res.episode}: {res.termination} @ {int(res.metrics['length'])}")
    bar.close()
    order = {name: i for i, name in enumerate(spec.controllers)}
    results.sort(key=lambda r: (order[r.controller], r.episode))
    summary = summarize(results, spec.controllers)
    paths: dict[str, Path] = {}
    if out is not None:
        out = Path(out)
        config = {"study": to_dict(spec), "env": to_dict(spec.env_config()), "controllers": configs}
        env_config = spec.env_config()
        keep = [episode_log.from_result(r, env_config) for r in episode_log.select(results, spec.save_episodes)]
        paths = write_outputs(out, results, summary, config, keep)
        if plots:
            title = f"{spec.distribution}, {spec.episodes} episodes, {spec.perception} perception"
            dstar = spec.env_config().scenario.desired_distance
            paths["plot_length"] = box_plot(results, spec.controllers, "length", title, out / "box_length")[0]
            paths["plot_distance"] = box_plot(results, spec.controllers, "avg_distance", title,
                                              out / "box_distance", reference=dstar)[0]
    return Results(spec, results, summary, paths)
