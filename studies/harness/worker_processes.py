"""Episodes in worker processes that the study watches one by one, so a process that dies fails only
its own episode.

Each worker is a spawned process fed one task at a time over a pipe, so the parent always knows which
episode a worker is running. A worker that ends without sending its result (``os._exit`` in plugin
code, a segfault in an extension, the OOM killer's SIGKILL, a ``kill`` of that worker alone) fails
that episode with the reason (``rollout.died``), a fresh worker takes its place, and the study goes
on; so does a result that cannot be read back. Only a signal that the study itself got (Ctrl-C, or
a SIGTERM or SIGHUP sent to its whole process group) stops it, with the episode left to a resume.
An error that ``run_episode`` raises (not a controller's fault: a file changed under the study,
say) is raised again in the parent.
"""

from __future__ import annotations

import contextlib
import multiprocessing
import os
import signal
import time
from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from multiprocessing.connection import Connection, wait
from typing import TYPE_CHECKING, Any

from studies.harness.stopping import init_worker

if TYPE_CHECKING:  # the episode code (the simulator) loads in the workers, and where a worker dies
    from studies.harness.rollout import EpisodeResult, EpisodeTask

STOPPED_BY = (signal.SIGINT, signal.SIGTERM, signal.SIGHUP)  # what a stop of the whole study sends each process
STOP_GRACE_S = 0.2  # for the parent's own copy of a signal that killed a worker to be handled
_HINTS: dict[int, str] = {signal.SIGKILL: " (the OOM killer, or kill -9)",
                          signal.SIGSEGV: " (a crash in compiled code)", signal.SIGBUS: " (a crash in compiled code)",
                          signal.SIGABRT: " (an abort in compiled code)"}


class StudyInterruptedError(RuntimeError):
    """The study stopped before every episode ran (a Ray node was lost); what finished is kept."""


def _serve(conn: Connection, parent: int) -> None:
    """A worker's loop: a task in, ``("ok", result)`` or ``("raised", error)`` out, until told to stop."""
    from studies.harness.rollout import run_episode

    init_worker(parent)
    while True:
        try:
            task = conn.recv()
        except EOFError:
            return
        if task is None:
            return
        try:
            reply: tuple[str, Any] = ("ok", run_episode(task))
        except Exception as exc:  # raised again in the parent, which decides
            reply = ("raised", exc)
        try:
            conn.send(reply)
        except Exception as exc:  # an error that does not pickle: its text does
            conn.send(("raised", RuntimeError(f"{type(exc).__name__} in a worker: {exc}")))


def how_it_ended(exitcode: int | None) -> str:
    """The reason a worker ended without a result, for the episode's error."""
    if exitcode is not None and exitcode < 0:
        try:
            name = signal.Signals(-exitcode).name
        except ValueError:
            name = f"signal {-exitcode}"
        return f"the episode's worker process was killed by {name}{_HINTS.get(-exitcode, '')}"
    return f"the episode's worker process exited with status {exitcode} before the episode ended " \
           f"(os._exit or a crash in controller code)"


@dataclass
class _Worker:
    process: Any  # multiprocessing's SpawnProcess
    conn: Connection
    task: EpisodeTask | None = None


class WorkerPool:
    """Spawned worker processes that outlive one batch of episodes (an optimiser's many evaluations
    reuse them), with the study's stopping rules: workers ignore Ctrl-C and die with their parent,
    and any stop terminates the running episodes instead of waiting for them."""

    def __init__(self, workers: int) -> None:
        self.workers = max(1, workers)
        self._idle: list[_Worker] = []
        self._busy: list[_Worker] = []
        self._context = multiprocessing.get_context("spawn")

    def __enter__(self) -> WorkerPool:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close(terminate=exc[0] is not None)

    def _start(self) -> _Worker:
        mine, theirs = self._context.Pipe()
        process = self._context.Process(target=_serve, args=(theirs, os.getpid()), name="chasebench-episode")
        process.start()
        theirs.close()
        return _Worker(process, mine)

    def run(self, todo: Sequence[EpisodeTask]) -> Iterator[EpisodeResult]:
        """Results in completion order, one per task: an episode whose worker died is a failed one."""
        queue = list(reversed(todo))
        finished = False
        try:
            while queue or self._busy:
                while queue and len(self._busy) < self.workers:
                    self._busy.append(self._hand(queue.pop()))
                ready = wait([w.conn for w in self._busy] + [w.process.sentinel for w in self._busy])
                for worker in [w for w in self._busy if w.conn in ready or w.process.sentinel in ready]:
                    yield self._collect(worker)
            finished = True
        finally:  # on any stop (error, Ctrl-C, SIGTERM, the consumer giving up) nothing more runs
            if not finished:
                self.close(terminate=True)

    def _hand(self, task: EpisodeTask) -> _Worker:
        """A worker sent ``task``: an idle one if it is still alive (one that died between episodes
        would fail the send), else a fresh one; a send that finds it dead anyway goes to a fresh one."""
        worker = self._idle.pop() if self._idle else self._start()
        if not worker.process.is_alive():
            self._discard(worker)
            worker = self._start()
        try:
            worker.conn.send(task)
        except (BrokenPipeError, ConnectionResetError, EOFError):  # it died after the check
            self._discard(worker)
            worker = self._start()
            worker.conn.send(task)
        worker.task = task
        return worker

    @staticmethod
    def _discard(worker: _Worker) -> None:
        """End ``worker`` (dead already, or no longer trusted with an episode) and free its pipe."""
        if worker.process.is_alive():
            worker.process.kill()
        worker.process.join(timeout=5)
        worker.conn.close()

    def _collect(self, worker: _Worker) -> EpisodeResult:
        """The result of ``worker``'s task, or the failed result of a worker that died running it or
        sent a result that cannot be read back."""
        from studies.harness.rollout import UNREADABLE_RESULT, died

        task = worker.task
        assert task is not None
        self._busy.remove(worker)
        worker.task = None
        reply = None
        try:
            if worker.conn.poll():
                reply = worker.conn.recv()
        except (EOFError, OSError):
            reply = None  # it died mid-send
        except Exception as exc:  # it does not unpickle (an error whose __init__ its args do not fit, say)
            self._discard(worker)  # its pipe may be mid-message: a fresh worker takes the next episode
            return died(task, f"its result could not be read back from its worker process "
                              f"({type(exc).__name__}: {exc})", UNREADABLE_RESULT)
        if reply is None:
            worker.process.join(timeout=5)
            worker.conn.close()
            code = worker.process.exitcode
            if code is not None and -code in STOPPED_BY:
                time.sleep(STOP_GRACE_S)  # a stop of the whole study raises StudyStopped in here
            return died(task, how_it_ended(code))
        self._idle.append(worker)
        kind, value = reply
        if kind == "raised":
            raise value
        return value  # type: ignore[no-any-return]

    def close(self, terminate: bool = False) -> None:
        """Stop the workers: idle ones are asked to leave; running episodes end now (nothing waits for
        an episode nobody will read)."""
        workers, self._idle, self._busy = self._idle + self._busy, [], []
        for worker in workers:
            if worker.task is None:
                with contextlib.suppress(OSError):
                    worker.conn.send(None)
            elif worker.process.is_alive():
                worker.process.terminate()
        for worker in workers:
            worker.process.join(timeout=5)
            if worker.process.is_alive():
                worker.process.kill()
                worker.process.join(timeout=5)
            worker.conn.close()
