"""DAgger (Ross, Gordon and Bagnell, 2011) from the privileged oracle to the student, on torch.

The ``imitation`` package has DAgger, but pins gymnasium ~0.29 and stable-baselines3 ~2.2, which
conflict with this project's gymnasium 1.4 and SB3 2.9; the loop is short, so it is written here.

Each iteration flies the recipe's episodes (``studies.distill.rollout``: the expert's command with
probability beta, the current student's otherwise, every state labelled by the expert), adds them to
the data set and trains the student on all of it (``studies.distill.fit``). The input
standardisation is frozen from iteration 0's data. A run folder holds:

- ``recipe.json``: the recipe and the code's version; ``--resume`` refuses a folder of another recipe
  (but for more ``iterations``: a finished run can be extended);
- ``data/iter_NN.npz``: each iteration's observations and labels (arrays only, read without pickle);
- ``students/iter_NN.pt`` and ``.json``: the student after each iteration with its card, and
  ``iter_NN.optim.pt``, the optimiser's tensors, so a resumed run continues bit for bit;
- ``progress.csv``: a row per finished iteration (written last: a row means the iteration is whole);
- ``tb/``: TensorBoard scalars.

While a run trains it holds the folder's lock (``studies.harness.folder_lock``): a second run into
the same folder stops before it writes anything.
"""

from __future__ import annotations

import csv
import json
import multiprocessing
import os
import pickle
import time
from collections.abc import Callable, Iterator
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import torch
from tqdm import tqdm

from controllers.atomic_files import write_text_atomic
from controllers.policy_file import CorruptPolicyError, PolicyError, read_state_dict
from controllers.student_network import StudentCard, read_card
from controllers.typed_config import ConfigError, error_line
from perception.weights_file import check_sha256
from studies.distill.fit import fit
from studies.distill.network import StudentMlp, export, standardisation, weights
from studies.distill.recipe import Recipe
from studies.distill.rollout import Rollout, RolloutTask, roll
from studies.harness.folder_lock import LOCK, acquire
from studies.harness.provenance import code_version
from studies.harness.stopping import init_worker

PROGRESS_FIELDS = ("iteration", "beta", "episodes", "kept", "student_step_fraction", "samples", "onpolicy_loss",
                   "loss", "expert_failures", "wall_s")


class RunFolderError(ConfigError):
    """A run folder that holds another run (or none, on ``--resume``)."""


@dataclass(frozen=True)
class Progress:
    iteration: int
    beta: float
    episodes: int
    kept: int
    student_step_fraction: float
    samples: int
    onpolicy_loss: float  # the previous student's error on this iteration's states, before retraining
    loss: float
    expert_failures: int
    wall_s: float

    def row(self) -> dict[str, str]:
        return {k: f"{getattr(self, k):.6g}" if isinstance(getattr(self, k), float) else str(getattr(self, k))
                for k in PROGRESS_FIELDS}


def student_path(run: Path, iteration: int) -> Path:
    """Where iteration ``iteration``'s student is (its card and optimiser state beside it)."""
    return run / "students" / f"iter_{iteration:02d}.pt"


def read_progress(run: Path) -> list[dict[str, str]]:
    """The rows of the run's ``progress.csv``, one per finished iteration (none for a new run)."""
    path = run / "progress.csv"
    if not path.is_file():
        return []
    with path.open(newline="") as fh:
        return list(csv.DictReader(fh))


def _append_progress(run: Path, progress: Progress) -> None:
    path = run / "progress.csv"
    rows = [*read_progress(run), progress.row()]
    lines = [",".join(PROGRESS_FIELDS)] + [",".join(r[k] for k in PROGRESS_FIELDS) for r in rows]
    write_text_atomic(path, "\n".join(lines) + "\n")


class _Rollouts:
    """The rollout workers of a whole run (spawned once: each keeps its envs and the expert's built
    problem), with the study's worker rules: they ignore Ctrl-C and exit when the trainer is gone."""

    def __init__(self, workers: int) -> None:
        self._pool = None
        if workers > 1:
            self._pool = ProcessPoolExecutor(workers, mp_context=multiprocessing.get_context("spawn"),
                                             initializer=init_worker, initargs=(os.getpid(),))

    def __enter__(self) -> _Rollouts:
        return self

    def __exit__(self, *exc: object) -> None:
        if self._pool is not None:
            self._pool.shutdown(wait=exc[0] is None, cancel_futures=True)

    def __call__(self, tasks: list[RolloutTask]) -> Iterator[Rollout]:
        """The tasks' rollouts in task order, whatever the worker count."""
        return iter(map(roll, tasks)) if self._pool is None else self._pool.map(roll, tasks)


def recorded(run: Path) -> dict[str, Any]:
    """The run's ``recipe.json``: its recipe and the code it was trained with."""
    path = run / "recipe.json"
    try:
        record = json.loads(path.read_text())
        recipe = record.get("recipe") if isinstance(record, dict) else None
        if isinstance(recipe, dict) and isinstance(recipe.get("mixture"), dict) and "iterations" in recipe \
                and isinstance(record.get("code"), dict):
            return record
    except (OSError, UnicodeDecodeError, json.JSONDecodeError):
        pass
    raise RunFolderError(f"{path} is unreadable or not a run's record (recipe and code): allowed only the file "
                         "train-distilled wrote")


def _same_recipe(a: dict[str, Any], b: dict[str, Any]) -> bool:
    """Equal but for ``iterations``, the mixture's order included (it orders the episodes' seeds)."""
    strip = {"iterations": None, "mixture": None}
    return {**a, **strip} == {**b, **strip} and list(a["mixture"].items()) == list(b["mixture"].items())


def _open_run(recipe: Recipe, run: Path, resume: bool) -> int:
    """The first iteration still to fly: 0 for a new run, after the last finished one on resume
    (``run`` exists and this process holds its lock)."""
    record = {"recipe": recipe.to_json(), "code": code_version()}
    path = run / "recipe.json"
    if path.exists():
        if not resume:
            raise RunFolderError(f"{run} already holds a run: add --resume to continue it, or choose another --out")
        before = recorded(run)
        if not _same_recipe(before["recipe"], record["recipe"]):
            raise RunFolderError(f"{run} was trained with another recipe: allowed --resume only with the same one "
                                 "(more iterations excepted)")
        if before["code"] != record["code"]:
            raise RunFolderError(f"{run} was trained with other code (sources {before['code'].get('sources_sha256')}):"
                                 " a resume would not continue it bit for bit; start a new run")
        finished = len(read_progress(run))
        if recipe.iterations < finished:
            raise RunFolderError(f"iterations={recipe.iterations} is invalid for {run}: it has finished {finished}; "
                                 f"allowed >= {finished}")
        if recipe.iterations != before["recipe"]["iterations"]:
            write_text_atomic(path, json.dumps(record, indent=1) + "\n")
        return finished
    if resume:
        raise RunFolderError(f"{run} holds no run to resume (no recipe.json): leave out --resume to start one")
    if any(p.name != LOCK for p in run.iterdir()):
        raise RunFolderError(f"--out {run} is not empty and holds no run: allowed a new or empty folder")
    write_text_atomic(path, json.dumps(record, indent=1) + "\n")
    return 0


def _card(recipe: Recipe, mean: tuple[float, ...], std: tuple[float, ...], iteration: int) -> StudentCard:
    training = {"method": "DAgger", "expert": "oracle", "recipe": recipe.to_json(), "iteration": iteration,
                "code": code_version()}
    return StudentCard(recipe.observation, mean, std, recipe.network.activation, recipe.network.hidden, training)


def _replace(path: Path, write: Callable[[Any], None]) -> None:
    """``write(file)`` into a temporary file beside ``path``, renamed over it: never half-written."""
    tmp = path.with_name(path.name + ".tmp")
    with tmp.open("wb") as fh:
        write(fh)
    os.replace(tmp, path)


@dataclass
class _State:
    """What a run carries from iteration to iteration."""

    model: StudentMlp
    optimizer: torch.optim.Optimizer
    observations: list[np.ndarray]
    labels: list[np.ndarray]
    card: StudentCard | None  # None until iteration 0 has fixed the standardisation


def _state(recipe: Recipe, run: Path, start: int) -> _State:
    """A fresh network (seeded by the recipe) or, on resume, the last finished iteration's, its
    weights checked against their card, and the data of the finished iterations."""
    torch.manual_seed(recipe.seed)
    model = StudentMlp(recipe.observation.size, recipe.network.hidden, recipe.network.activation)
    optimizer = torch.optim.Adam(model.parameters(), lr=recipe.fit.learning_rate)
    state = _State(model, optimizer, [], [], None)
    if not start:
        return state
    last = student_path(run, start - 1)
    try:
        state.card = read_card(last.with_suffix(".json"))
        check_sha256(last, state.card.weights_sha256, "student", last.with_suffix(".json"), CorruptPolicyError)
        model.load_state_dict(read_state_dict(last))
        optimizer.load_state_dict(torch.load(last.with_suffix(".optim.pt"), weights_only=True))
        for i in range(start):
            with np.load(run / "data" / f"iter_{i:02d}.npz", allow_pickle=False) as data:
                state.observations.append(data["observations"])
                state.labels.append(data["labels"])
    except (PolicyError, OSError, RuntimeError, KeyError, ValueError, pickle.UnpicklingError) as exc:
        raise RunFolderError(f"{run}: iteration {start - 1}'s files cannot be resumed from "
                             f"({type(exc).__name__}: {error_line(exc)[:200]}); start a new run") from None
    return state


def _iteration(recipe: Recipe, run: Path, i: int, state: _State, rollouts: _Rollouts, bar: Any) -> Progress:
    """Fly iteration ``i``'s episodes, add their labelled states, retrain, and save the student."""
    t0 = time.perf_counter()
    card = state.card
    beta = recipe.beta.at(i) if card is not None else 1.0  # no student before iteration 0 has trained one
    student = weights(state.model) if card is not None else None
    tasks = [RolloutTask(d, s, beta, recipe.max_steps, recipe.perception, recipe.observation, student,
                         card.to_json() if card is not None else None) for d, s in recipe.episodes(i)]
    flown = []
    for r in rollouts(tasks):
        flown.append(r)
        bar.update()
        bar.set_postfix_str(f"iteration {i} beta {beta:.3g}: {r.distribution} {'kept' if r.kept else 'lost'} "
                            f"@ {len(r.labels)}")
    obs = np.concatenate([r.observations for r in flown])
    lab = np.concatenate([r.labels for r in flown])
    (run / "data").mkdir(exist_ok=True)
    _replace(run / "data" / f"iter_{i:02d}.npz", lambda fh: np.savez(fh, observations=obs, labels=lab))
    if card is None:
        card = _card(recipe, *standardisation(obs), i)
    mean, std = np.asarray(card.mean, dtype=np.float32), np.asarray(card.std, dtype=np.float32)
    with torch.no_grad():  # iteration 0: the untrained network's error
        onpolicy = float(torch.nn.functional.mse_loss(state.model(torch.from_numpy((obs - mean) / std)),
                                                      torch.from_numpy(lab)))
    state.observations.append(obs)
    state.labels.append(lab)
    loss = fit(state.model, state.optimizer, np.concatenate(state.observations), np.concatenate(state.labels),
               mean, std, recipe.fit.epochs, recipe.fit.batch_size, recipe.seed * 1000 + i)
    path = student_path(run, i)
    state.card = export(state.model, _card(recipe, card.mean, card.std, i), path)
    _replace(path.with_suffix(".optim.pt"), lambda fh: torch.save(state.optimizer.state_dict(), fh))
    steps = sum(len(r.labels) for r in flown)
    p = Progress(i, beta, len(flown), sum(r.kept for r in flown), sum(r.student_steps for r in flown) / steps,
                 sum(map(len, state.labels)), onpolicy, loss, sum(r.expert_failures for r in flown),
                 time.perf_counter() - t0)
    _append_progress(run, p)  # last: a row means the iteration is whole
    return p


def train(recipe: Recipe, run: Path, workers: int = 2, resume: bool = False, progress: bool = True,
          tensorboard: bool = True) -> list[Progress]:
    """Run (or continue) DAgger into ``run``; returns the iterations flown by this call. Torch's
    global random state and thread count are the caller's again afterwards."""
    if run.exists() and not run.is_dir():
        raise RunFolderError(f"--out {run} is a file: give a folder")
    created = not run.exists()
    run.mkdir(parents=True, exist_ok=True)
    lock = acquire(run, "another training run")
    try:
        try:
            start = _open_run(recipe, run, resume)
        except RunFolderError:
            if created:  # nothing of a refused run stays behind
                (run / LOCK).unlink(missing_ok=True)
                run.rmdir()
            raise
        return _train(recipe, run, start, workers, progress, tensorboard)
    finally:
        os.close(lock)


def _train(recipe: Recipe, run: Path, start: int, workers: int, progress: bool, tensorboard: bool) -> list[Progress]:
    threads = torch.get_num_threads()
    writer = None
    per_iteration = len(recipe.episodes(0))
    bar = tqdm(total=recipe.iterations * per_iteration, initial=start * per_iteration, unit="ep",
               desc="DAgger", disable=not progress, dynamic_ncols=True)
    done: list[Progress] = []
    try:
        with torch.random.fork_rng(devices=[]), _Rollouts(workers) as rollouts:
            torch.set_num_threads(1)
            state = _state(recipe, run, start)
            if tensorboard:
                from torch.utils.tensorboard import SummaryWriter  # loads TensorBoard only when asked

                writer = SummaryWriter(str(run / "tb"))
            for i in range(start, recipe.iterations):
                p = _iteration(recipe, run, i, state, rollouts, bar)
                done.append(p)
                if writer is not None:
                    for k in ("beta", "kept", "student_step_fraction", "samples", "onpolicy_loss", "loss", "wall_s"):
                        writer.add_scalar(f"dagger/{k}", getattr(p, k), i)
                    writer.flush()
    finally:
        bar.close()
        torch.set_num_threads(threads)
        if writer is not None:
            writer.close()
    return done
