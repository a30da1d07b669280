"""Where a study's episodes run: a local process pool, or Ray (one machine or a cluster).

Both run the same ``run_episode`` on the same tasks, so they give the same results; they only
differ in where. Results arrive in completion order; the caller sorts them.
"""

from __future__ import annotations

import multiprocessing
import os
import sys
from collections.abc import Iterator, Sequence
from concurrent.futures import ProcessPoolExecutor, as_completed
from concurrent.futures.process import BrokenProcessPool

from controllers.config import ConfigError
from studies.rollout import EpisodeResult, EpisodeTask, run_episode

EXECUTORS = ("local", "ray")


class StudyInterruptedError(RuntimeError):
    """The study stopped before every episode ran (a worker died); what finished is kept."""


def local(todo: Sequence[EpisodeTask], workers: int) -> Iterator[EpisodeResult]:
    if workers <= 1 or len(todo) <= 1:
        for task in todo:
            yield run_episode(task)
        return
    ctx = multiprocessing.get_context("spawn")
    with ProcessPoolExecutor(max_workers=min(workers, len(todo)), mp_context=ctx) as pool:
        futures = [pool.submit(run_episode, t) for t in todo]
        try:
            for fut in as_completed(futures):
                yield fut.result()
        except BrokenProcessPool as exc:
            for fut in futures:
                fut.cancel()
            raise StudyInterruptedError(f"a worker process died ({exc}); finished episodes are kept: "
                                        f"rerun with the same --out to resume") from None


def ray(todo: Sequence[EpisodeTask], workers: int, address: str | None = None) -> Iterator[EpisodeResult]:
    """Tasks of one CPU each. Without ``address`` a local Ray of ``workers`` CPUs is started; with one,
    the cluster's nodes need chasebench (and any ``module:Class`` controller) importable."""
    try:
        import ray as ray_lib
    except ImportError:
        raise ConfigError("--executor ray needs Ray: pip install 'chasebench[ray]'") from None
    started = not ray_lib.is_initialized()
    if started:
        # workers see the driver's import path, so module:Class controllers resolve on a local cluster
        env = {"PYTHONPATH": os.pathsep.join(p for p in sys.path if p)}
        kwargs = {"address": address} if address else {"num_cpus": workers}
        ray_lib.init(**kwargs, include_dashboard=False, log_to_driver=False, runtime_env={"env_vars": env})
    try:
        remote = ray_lib.remote(num_cpus=1, max_retries=0)(run_episode)
        pending = [remote.remote(t) for t in todo]
        while pending:
            done, pending = ray_lib.wait(pending, num_returns=1)
            try:
                yield ray_lib.get(done[0])
            except ray_lib.exceptions.RayError as exc:  # a worker killed or lost: keep what finished
                for ref in pending:
                    ray_lib.cancel(ref, force=True)
                raise StudyInterruptedError(f"a Ray worker failed ({type(exc).__name__}); finished episodes are "
                                            f"kept: rerun with the same --out to resume") from None
    finally:
        if started:
            ray_lib.shutdown()


def execute(todo: Sequence[EpisodeTask], workers: int, executor: str = "local",
            address: str | None = None) -> Iterator[EpisodeResult]:
    if executor not in EXECUTORS:
        raise ConfigError(f"executor={executor!r} is invalid: allowed {', '.join(EXECUTORS)}")
    if executor == "ray":
        return ray(todo, workers, address)
    if address:
        raise ConfigError("--ray-address needs --executor ray")
    return local(todo, workers)
