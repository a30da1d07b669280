"""Episodes in worker processes fail one by one, whatever the fault: a worker that a SIGTERM kills
while the study itself got none fails its episode (the study finishes with exit status 4 and
resumes as after any other death), while a SIGTERM the study got too stops it for a resume; a
result that does not unpickle in the study fails its episode; a worker that died between episodes
is replaced; and every error class of the project survives the pipe from a worker.

The command lines run through ``forked_cli`` on projected perception with a few steps, as in
``test_fault_injection``.
"""

from __future__ import annotations

import importlib
import inspect
import json
import os
import pickle
import pkgutil
import signal
import sys
from pathlib import Path

import pytest
from cli_scripts import script
from fault_plugin_base import ON_SEED_1
from forked_cli import run_many

from studies import StudySpec
from studies.harness.rollout import UNREADABLE_RESULT, EpisodeTask
from studies.harness.run import tasks
from studies.harness.worker_processes import WorkerPool

ROOT = Path(__file__).resolve().parents[1]
PLUGINS = '''
import multiprocessing
import os
import signal

from controllers.base import Controller, VelocityCommand
from perception.detector import Detector
''' + ON_SEED_1 + '''


class TerminatesItsWorkerOnSeed1(_OnSeed1):
    name = "terminates"

    def fault(self):
        os.kill(os.getpid(), signal.SIGTERM)  # this worker alone: the study itself got no signal


class StopsTheStudyOnSeed1(_OnSeed1):
    name = "stops"

    def fault(self):
        os.kill(os.getppid(), signal.SIGTERM)  # the study and its worker, as a kill of their process group
        os.kill(os.getpid(), signal.SIGTERM)


class TwoPartError(Exception):
    """Pickles but does not unpickle: its args hold one string, its __init__ wants two."""

    def __init__(self, what, why):
        super().__init__(f"{what} {why}")


class RefusesInWorkers(Detector):
    """Builds in the study's own process (its check of the front-end), raises in an episode's worker."""

    def __init__(self):
        if multiprocessing.current_process().name == "chasebench-episode":
            raise TwoPartError("this detector", "runs in no worker")

    def detect(self, image):
        return []
'''
QUICK = ["--episodes", "3", "--max-steps", "8", "--workers", "1", "--quiet", "--no-plots"]
TERMINATES = ["--perception", "projected", "--controllers", "worker_fault_plugins:TerminatesItsWorkerOnSeed1", *QUICK]


@pytest.fixture(scope="module")
def plugins(tmp_path_factory) -> Path:
    """A folder holding ``worker_fault_plugins.py``, importable here and in spawned workers."""
    folder = tmp_path_factory.mktemp("plugins")
    (folder / "worker_fault_plugins.py").write_text(PLUGINS)
    sys.path.insert(0, str(folder))
    yield folder
    sys.path.remove(str(folder))
    sys.modules.pop("worker_fault_plugins", None)


@pytest.fixture(scope="module")
def runs(plugins, tmp_path_factory):
    """Every command line below, run once in order: name -> (result, its --out)."""
    d = tmp_path_factory.mktemp("runs")
    calls = {
        "terminate": TERMINATES,
        "terminate_resume": TERMINATES,
        "terminate_retry": [*TERMINATES, "--retry-failed"],
        "stop": ["--perception", "projected", "--controllers", "worker_fault_plugins:StopsTheStudyOnSeed1", *QUICK],
        "unreadable": ["--perception", "yolo", "--set", "env.detector.name=worker_fault_plugins:RefusesInWorkers",
                       "--controllers", "pid", *QUICK],
    }
    outs = {name: d / name.split("_")[0] for name in calls}
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(plugins), str(ROOT)])}
    todo = [(script("case_study.py"), [*argv, "--out", str(outs[name])], d) for name, argv in calls.items()]
    results = run_many(todo, env=env, timeout=120)
    return {name: (proc, outs[name]) for name, proc in zip(calls, results, strict=True)}


def _one_line(proc, code: int, *needles: str) -> None:
    assert proc.returncode == code, (proc.returncode, proc.stderr)
    assert proc.stderr.count("\n") == 1 and "Traceback" not in proc.stderr, proc.stderr
    for needle in needles:
        assert needle in proc.stderr, proc.stderr


# ---------------------------------------------------------------------------------- command lines
def test_a_worker_that_a_sigterm_kills_fails_its_episode_and_the_resume_finishes(runs):
    """The study got no signal: a failed episode like any other death, not a stopped study (exit 3)."""
    first, out = runs["terminate"]
    _one_line(first, 4, "1 of 3 episodes failed", "--retry-failed")
    assert "killed by SIGTERM" in (out / "episodes.csv").read_text()
    again, _ = runs["terminate_resume"]
    _one_line(again, 4, "1 of 3 episodes failed")  # finishes: the failed episode is not run again
    assert "resumed: 3 episodes" in again.stdout
    retry, _ = runs["terminate_retry"]  # asked to, it runs the failed episode again (which dies again)
    _one_line(retry, 4, "1 of 3 episodes failed")
    assert "resumed: 2 episodes" in retry.stdout
    lines = [json.loads(line) for line in (out / "episodes.jsonl").read_text().splitlines()]
    assert [(r["episode"], r["failed"]) for r in lines[3:]] == [(1, True)]  # one more line: the retried episode


def test_a_sigterm_that_the_study_got_too_stops_it_for_a_resume(runs):
    proc, out = runs["stop"]
    _one_line(proc, 143, "terminated (SIGTERM)", "rerun with the same --out to resume")
    lines = (out / "episodes.jsonl").read_text().splitlines()
    assert [json.loads(line)["episode"] for line in lines] == [0]  # the stopped episode is left to the resume


def test_a_result_that_does_not_unpickle_fails_its_episode_and_the_study_goes_on(runs):
    proc, out = runs["unreadable"]
    _one_line(proc, 4, "3 of 3 episodes failed", f"pid: {UNREADABLE_RESULT} x3")
    assert "could not be read back from its worker process (TypeError: TwoPartError" in \
        (out / "episodes.csv").read_text()


# -------------------------------------------------------------------------------------- the pool
def _tasks(n: int) -> list[EpisodeTask]:
    return tasks(StudySpec(controllers=("pid",), episodes=n, max_steps=8, workers=1))


def test_a_result_that_cannot_be_read_back_fails_its_episode_and_a_fresh_worker_runs_the_next():
    todo = _tasks(3)
    with WorkerPool(1) as pool:
        (first,) = pool.run(todo[:1])
        (worker,) = pool._idle
        worker.conn.recv = lambda: pickle.loads(worker.conn.recv_bytes()[:-1])  # type: ignore[method-assign]
        garbled, after = pool.run(todo[1:])
    assert not first.failed and garbled.failed and garbled.episode == 1
    assert garbled.error.startswith(f"{UNREADABLE_RESULT}: its result could not be read back")
    assert not after.failed and after.episode == 2


@pytest.mark.parametrize("seen_dead", [True, False], ids=["seen-dead", "dies-after-the-check"])
def test_a_worker_that_died_between_episodes_is_replaced(monkeypatch, seen_dead):
    todo = _tasks(2)
    with WorkerPool(1) as pool:
        (first,) = pool.run(todo[:1])
        (idle,) = pool._idle
        idle.process.kill()
        idle.process.join()
        if not seen_dead:  # the send finds it dead: a fresh worker gets the task
            monkeypatch.setattr(idle.process, "is_alive", lambda: True)
        (second,) = pool.run(todo[1:])
    assert not first.failed and not second.failed and second.episode == 1


# ------------------------------------------------------------------------------------ error classes
def _error_classes() -> list[type[BaseException]]:
    """Every exception class the project's packages define, by qualified name."""
    found: dict[str, type[BaseException]] = {}
    for package in ("controllers", "perception", "sim", "studies"):
        root = importlib.import_module(package)
        for info in pkgutil.walk_packages(root.__path__, f"{package}."):
            try:
                module = importlib.import_module(info.name)
            except ImportError:  # an optional dependency (ray, ultralytics, onnxruntime) not installed
                continue
            for value in vars(module).values():
                if isinstance(value, type) and issubclass(value, BaseException) and value.__module__ == info.name:
                    found[f"{value.__module__}.{value.__qualname__}"] = value
    return [found[k] for k in sorted(found)]


def _raised(cls: type[BaseException]) -> BaseException:
    """An instance of ``cls`` made as the project raises it: a message, or its ``__init__``'s arguments."""
    params = list(inspect.signature(cls.__init__).parameters.values())[1:]
    if cls.__init__ is BaseException.__init__ or any(p.kind is p.VAR_POSITIONAL for p in params):
        return cls("weights.pt is corrupt")
    example = {"str": "weights.pt is corrupt", "Path": Path("weights.pt"), "int": int(signal.SIGTERM)}
    return cls(*(example[str(p.annotation)] for p in params))


def test_the_project_defines_the_error_classes_checked_below():
    names = {c.__name__ for c in _error_classes()}
    assert {"CorruptPolicyError", "CorruptDetectorWeightsError", "CorruptWeightsError", "StudyStopped"} <= names


@pytest.mark.parametrize("cls", _error_classes(), ids=lambda c: c.__qualname__)
def test_every_error_class_of_the_project_survives_the_pipe_from_a_worker(cls):
    error = _raised(cls)
    back = pickle.loads(pickle.dumps(error))
    assert type(back) is cls and str(back) == str(error) and vars(back) == vars(error)
