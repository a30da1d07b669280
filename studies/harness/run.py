"""``run_study``: paired episodes of several controllers on an executor, journaled, then the outputs.

With an output folder the study is resumable: finished episodes are journaled as they arrive
(``studies.harness.journal``), and a rerun with the same ``--out`` runs only the missing ones: an
episode recorded as failed (its controller raised or hung, or its process died) is not run again
unless ``retry_failed`` (``--retry-failed``) asks for it. The final
files are written from all of them, sorted, so they do not depend on the order episodes finished in.
Everything is validated, and every file the results depend on hashed (``studies.harness.provenance``),
before anything is written; the folder is locked while the study runs.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

from tqdm import tqdm

from controllers.registry import make, resolve
from controllers.typed_config import to_dict
from sim.frontends import check_front_end
from studies.harness import episode_log
from studies.harness.executors import execute
from studies.harness.journal import Journal
from studies.harness.metrics import metric_names
from studies.harness.provenance import check_unchanged, code_version, dependency_files
from studies.harness.results import summarize, write_outputs
from studies.harness.rollout import EpisodeResult, EpisodeTask
from studies.harness.spec import StudySpec
from studies.harness.stopping import stop_on_signals


@dataclass
class Results:
    spec: StudySpec
    episodes: list[EpisodeResult]
    summary: dict[str, Any]
    paths: dict[str, Path]
    resumed: int = 0  # episodes found done in the folder

    def of(self, controller: str) -> list[EpisodeResult]:
        return [r for r in self.episodes if r.controller == controller]

    @property
    def failed(self) -> list[EpisodeResult]:
        """Episodes recorded as failed (not lost targets: a controller that raised or hung, a process
        that died)."""
        return [r for r in self.episodes if r.failed]


def tasks(spec: StudySpec, files: dict[str, str] | None = None) -> list[EpisodeTask]:
    """Every (episode, controller) pair, each controller's typed config built and validated once."""
    env_config = spec.env_config()
    checked = tuple(sorted((files or {}).items()))
    configs = {name: make(name, spec.controller_config.get(name) or None).config for name in spec.controllers}
    return [
        EpisodeTask(name, configs[name], env_config, i, spec.seed + i,
                    spec.save_episodes != "none", step_budget_s=spec.step_budget_s, files=checked,
                    metrics=spec.metrics)
        for i in range(spec.episodes) for name in spec.controllers
    ]


def controller_configs(spec: StudySpec) -> dict[str, Any]:
    """The full config of each controller, defaults with the study's overrides (validated here), and
    the content hash of every file the controllers and the front-end read."""
    out, built = {}, []
    for name in spec.controllers:
        cls = resolve(name)
        ctl = make(name, spec.controller_config.get(name) or None)
        built.append(ctl)
        out[name] = {"class": f"{cls.__module__}:{cls.__qualname__}", "config": to_dict(ctl.config)}
    return {"controllers": out, "files": dependency_files(spec.env_config(), built, spec.metrics)}


def run_study(spec: StudySpec, out: str | Path | None = None, progress: bool = True,
              retry_failed: bool = False) -> Results:
    """Run every (episode, controller) pair not already in ``out`` (with ``retry_failed``, those
    recorded there as failed too); results do not depend on the worker count, the executor, or on
    being resumed."""
    env_config = spec.env_config()
    check_front_end(env_config.perception, env_config.detector)
    built = controller_configs(spec)
    configs, files = built["controllers"], built["files"]
    config = {"study": to_dict(spec), "env": to_dict(env_config), "controllers": configs}
    todo = tasks(spec, files)
    # the metric names are part of it: a journal written with other metrics cannot be mixed in
    fingerprint = {"study": spec.fingerprint(), "env": config["env"], "controllers": configs,
                   "metrics": list(metric_names(spec.metrics)),
                   "files": files, "code": code_version()}
    journal = Journal(Path(out), fingerprint) if out is not None else _NoJournal()
    with stop_on_signals(), journal:
        return _run(spec, out, todo, journal, config, files, progress, retry_failed)


def _run(spec: StudySpec, out: str | Path | None, todo: list[EpisodeTask], journal: Journal | _NoJournal,
         config: dict[str, Any], files: dict[str, str], progress: bool, retry_failed: bool) -> Results:
    env_config = spec.env_config()
    done = journal.open()
    if retry_failed:  # their new results are journaled after the old ones, which reading then replaces
        done = {k: r for k, r in done.items() if not r.failed}
    results = [done[k] for k in ((t.controller, t.episode) for t in todo) if k in done]
    remaining = [t for t in todo if (t.controller, t.episode) not in done]
    logs_dir = Path(out) / "episodes" if out is not None else None
    bar = tqdm(total=len(todo), initial=len(results), desc="episodes", unit="ep", disable=not progress,
               dynamic_ncols=True)
    for res in execute(remaining, spec.worker_count, spec.executor, spec.ray_address):
        if logs_dir is not None and res.trajectory is not None:
            log = episode_log.from_result(res, env_config)
            episode_log.save(logs_dir / episode_log.file_name(res.controller, res.episode), log)
            res = replace(res, trajectory=None)
        journal.append(res)
        results.append(res)
        bar.update()
        bar.set_postfix_str(f"{res.controller} ep{res.episode}: {res.termination} @ {int(res.metrics['length'])}")
    bar.close()
    check_unchanged(files)  # a file swapped during the last episodes would mix two versions
    order = {name: i for i, name in enumerate(spec.controllers)}
    results.sort(key=lambda r: (order[r.controller], r.episode))
    summary = summarize(results, spec.controllers, spec.seed)
    paths: dict[str, Path] = {}
    if out is not None:
        out = Path(out)
        paths = write_outputs(out, results, summary, config)
        if logs_dir is not None and spec.save_episodes != "none":
            keep = {episode_log.file_name(r.controller, r.episode)
                    for r in episode_log.select(results, spec.save_episodes)}
            for path in logs_dir.glob("*.npz"):
                if path.name not in keep:
                    path.unlink()
            paths["episodes_dir"] = logs_dir
    return Results(spec, results, summary, paths, resumed=len(done))


class _NoJournal:
    """A study without an output folder: nothing is journaled, locked or resumed."""

    def __enter__(self) -> _NoJournal:
        return self

    def __exit__(self, *exc: object) -> None:
        return None

    def open(self) -> dict[tuple[str, int], EpisodeResult]:
        return {}

    def append(self, result: EpisodeResult) -> None:
        return None
