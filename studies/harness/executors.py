"""Where a study's episodes run: a local process pool, or Ray (one machine or a cluster).

Both run the same ``run_episode`` on the same tasks, so they give the same results; they only
differ in where. Results arrive in completion order; the caller sorts them.
"""

from __future__ import annotations

import os
import sys
from collections.abc import Iterator, Sequence
from typing import TYPE_CHECKING, Any

from controllers.typed_config import ConfigError
from studies.harness.executor_names import EXECUTORS
from studies.harness.worker_processes import StudyInterruptedError, WorkerPool

if TYPE_CHECKING:  # the episode code (the simulator) loads when episodes run, not with the executor names
    from studies.harness.rollout import EpisodeResult, EpisodeTask

__all__ = ["EXECUTORS", "StudyInterruptedError", "WorkerPool", "execute", "local", "ray", "require_ray"]


def local(todo: Sequence[EpisodeTask], workers: int) -> Iterator[EpisodeResult]:
    """Episodes in spawned worker processes (one worker included), so a worker that dies fails only
    the episode it ran (``studies.harness.worker_processes``)."""
    if not todo:
        return
    with WorkerPool(min(workers, len(todo))) as pool:
        yield from pool.run(todo)


def ray(todo: Sequence[EpisodeTask], workers: int, address: str | None = None) -> Iterator[EpisodeResult]:
    """Tasks of one CPU each. Without ``address`` a local Ray of ``workers`` CPUs is started; with one,
    the cluster's nodes need chasebench (and any ``module:Class`` controller) importable."""
    from studies.harness.rollout import died, run_episode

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
        task_of = dict(zip(pending, todo, strict=True))
        crashed = (ray_lib.exceptions.WorkerCrashedError, ray_lib.exceptions.OutOfMemoryError)
        while pending:
            done, pending = ray_lib.wait(pending, num_returns=1)
            try:
                yield ray_lib.get(done[0])
            except ray_lib.exceptions.RayTaskError as exc:  # an error inside the episode code: the real one
                raise exc.as_instanceof_cause() from None
            except crashed as exc:  # the episode's worker died (os._exit, a segfault, out of memory)
                yield died(task_of[done[0]], f"the episode's Ray worker died ({type(exc).__name__})")
            except ray_lib.exceptions.RayError as exc:  # a node lost: keep what finished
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
