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
from typing import TYPE_CHECKING, Any

from controllers.typed_config import ConfigError
from studies.harness.stopping import init_worker

if TYPE_CHECKING:  # the episode code (the simulator) loads when episodes run, not with the executor names
    from studies.harness.rollout import EpisodeResult, EpisodeTask

EXECUTORS = ("local", "ray")


class StudyInterruptedError(RuntimeError):
    """The study stopped before every episode ran (a worker died); what finished is kept."""


class WorkerPool:
    """Spawned worker processes that outlive one batch of episodes (an optimiser's many evaluations
    reuse them), with the study's stopping rules: workers ignore Ctrl-C and die with their parent,
    and any stop terminates the running episodes instead of waiting for them."""

    def __init__(self, workers: int) -> None:
        self.workers = workers
        self._pool: ProcessPoolExecutor | None = None

    def __enter__(self) -> WorkerPool:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close(terminate=exc[0] is not None)

    def run(self, todo: Sequence[EpisodeTask]) -> Iterator[EpisodeResult]:
        """Results in completion order; in-process when one worker (or one task) is enough."""
        from studies.harness.rollout import run_episode
        if self.workers <= 1 or len(todo) <= 1:
            for task in todo:
                yield run_episode(task)
            return
        if self._pool is None:
            self._pool = ProcessPoolExecutor(max_workers=self.workers, mp_context=multiprocessing.get_context("spawn"),
                                             initializer=init_worker, initargs=(os.getpid(),))
        finished = False
        try:
            futures = [self._pool.submit(run_episode, t) for t in todo]
            for fut in as_completed(futures):
                yield fut.result()
            finished = True
        except BrokenProcessPool as exc:
            raise StudyInterruptedError(f"a worker process died ({exc}); finished episodes are kept: "
                                        f"rerun with the same --out to resume") from None
        finally:  # on any stop (error, Ctrl-C, SIGTERM, the consumer giving up) nothing more runs
            if not finished:
                self.close(terminate=True)

    def close(self, terminate: bool = False) -> None:
        pool, self._pool = self._pool, None
        if pool is None:
            return
        # the pool has no public way to stop running work (terminate_workers arrives in Python 3.14)
        processes = list((getattr(pool, "_processes", None) or {}).values())
        manager = getattr(pool, "_executor_manager_thread", None)
        pool.shutdown(wait=not terminate, cancel_futures=True)
        if terminate:
            _terminate(processes)
            # joined here, not at interpreter exit: CPython 3.11's exit hook can write to the wakeup
            # pipe this thread is closing ("Exception ignored ... Bad file descriptor" on stderr)
            if manager is not None:
                manager.join(timeout=5)


def local(todo: Sequence[EpisodeTask], workers: int) -> Iterator[EpisodeResult]:
    with WorkerPool(min(workers, len(todo))) as pool:
        yield from pool.run(todo)


def _terminate(processes: Sequence[Any]) -> None:
    """Stop the running episodes now instead of waiting for each to finish."""
    for process in processes:
        if process.is_alive():
            process.terminate()
    for process in processes:
        process.join(timeout=5)


def ray(todo: Sequence[EpisodeTask], workers: int, address: str | None = None) -> Iterator[EpisodeResult]:
    """Tasks of one CPU each. Without ``address`` a local Ray of ``workers`` CPUs is started; with one,
    the cluster's nodes need chasebench (and any ``module:Class`` controller) importable."""
    from studies.harness.rollout import run_episode

    ray_lib = require_ray()
    if not todo:
        return
    started = not ray_lib.is_initialized()
    if started:
        if address:
            ray_lib.init(address=address, include_dashboard=False, log_to_driver=False)
        else:
            # a local Ray's workers see the driver's import path, so module:Class controllers resolve
            env = {"PYTHONPATH": os.pathsep.join(p for p in sys.path if p)}
            ray_lib.init(num_cpus=workers, include_dashboard=False, log_to_driver=False,
                         runtime_env={"env_vars": env})
    pending: list[Any] = []
    try:
        remote = ray_lib.remote(num_cpus=1, max_retries=0)(run_episode)
        pending = [remote.remote(t) for t in todo]
        while pending:
            done, pending = ray_lib.wait(pending, num_returns=1)
            try:
                yield ray_lib.get(done[0])
            except ray_lib.exceptions.RayTaskError as exc:  # an error inside the episode code: the real one
                raise exc.as_instanceof_cause() from None
            except ray_lib.exceptions.RayError as exc:  # a worker killed or a node lost: keep what finished
                raise StudyInterruptedError(f"a Ray worker failed ({type(exc).__name__}); finished episodes are "
                                            f"kept: rerun with the same --out to resume") from None
    finally:
        for ref in pending:
            ray_lib.cancel(ref, force=True)
        if started:
            ray_lib.shutdown()


def require_ray() -> Any:
    """The ``ray`` module, or a clear error naming the extra that installs it."""
    try:
        import ray as ray_lib
    except ImportError:
        raise ConfigError("--executor ray needs Ray: pip install 'chasebench[ray]'") from None
    return ray_lib


def execute(todo: Sequence[EpisodeTask], workers: int, executor: str = "local",
            address: str | None = None) -> Iterator[EpisodeResult]:
    if executor not in EXECUTORS:
        raise ConfigError(f"executor={executor!r} is invalid: allowed {', '.join(EXECUTORS)}")
    if executor == "ray":
        return ray(todo, workers, address)
    if address:
        raise ConfigError("--ray-address needs --executor ray")
    return local(todo, workers)
