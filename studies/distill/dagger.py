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
"""

from __future__ import annotations

import csv
import json
import multiprocessing
import time
from collections.abc import Iterator
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import torch
from tqdm import tqdm

from controllers.atomic_files import write_text_atomic
from controllers.student_network import StudentCard, read_card
from controllers.typed_config import ConfigError
from studies.distill.fit import fit
from studies.distill.network import StudentMlp, export, standardisation, weights
from studies.distill.recipe import Recipe
from studies.distill.rollout import Rollout, RolloutTask, roll
from studies.harness.provenance import code_version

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
    return run / "students" / f"iter_{iteration:02d}.pt"


def read_progress(run: Path) -> list[dict[str, str]]:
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


def _rollouts(tasks: list[RolloutTask], workers: int) -> Iterator[Rollout]:
    """The tasks' rollouts in task order, whatever the worker count."""
    if workers <= 1:
        yield from map(roll, tasks)
        return
    with ProcessPoolExecutor(workers, mp_context=multiprocessing.get_context("spawn")) as pool:
        yield from pool.map(roll, tasks)


def _open_run(recipe: Recipe, run: Path, resume: bool) -> int:
    """The first iteration still to fly: 0 for a new run, after the last finished one on resume."""
    record = {"recipe": recipe.to_json(), "code": code_version()}
    path = run / "recipe.json"
    if path.exists():
        if not resume:
            raise RunFolderError(f"{run} already holds a run: add --resume to continue it, or choose another --out")
        before = json.loads(path.read_text())["recipe"]
        if {**before, "iterations": None} != {**record["recipe"], "iterations": None}:
            raise RunFolderError(f"{run} was trained with another recipe: allowed --resume only with the same one "
                                 "(more iterations excepted)")
        finished = len(read_progress(run))
        if recipe.iterations < finished:
            raise RunFolderError(f"iterations={recipe.iterations} is invalid for {run}: it has finished {finished}; "
                                 f"allowed >= {finished}")
        if recipe.iterations != before["iterations"]:
            write_text_atomic(path, json.dumps(record, indent=1) + "\n")
        return finished
    if resume:
        raise RunFolderError(f"{run} holds no run to resume (no recipe.json): leave out --resume to start one")
    run.mkdir(parents=True, exist_ok=True)
    write_text_atomic(path, json.dumps(record, indent=1) + "\n")
    return 0


def _card(recipe: Recipe, mean: tuple[float, ...], std: tuple[float, ...], iteration: int) -> StudentCard:
    training = {"method": "DAgger", "expert": "oracle", "recipe": recipe.to_json(), "iteration": iteration,
                "code": code_version()}
    return StudentCard(recipe.observation, mean, std, recipe.network.activation, recipe.network.hidden, training)


def train(recipe: Recipe, run: Path, workers: int = 2, resume: bool = False, progress: bool = True,
          tensorboard: bool = True) -> list[Progress]:
    """Run (or continue) DAgger into ``run``; returns the iterations flown by this call."""
    start = _open_run(recipe, run, resume)
    torch.set_num_threads(1)
    torch.manual_seed(recipe.seed)
    model = StudentMlp(recipe.observation.size, recipe.network.hidden, recipe.network.activation)
    optimizer = torch.optim.Adam(model.parameters(), lr=recipe.fit.learning_rate)
    data = [np.load(run / "data" / f"iter_{i:02d}.npz", allow_pickle=False) for i in range(start)]
    observations = [d["observations"] for d in data]
    labels = [d["labels"] for d in data]
    card: StudentCard | None = None
    if start:
        last = student_path(run, start - 1)
        card = read_card(last.with_suffix(".json"))
        model.load_state_dict(torch.load(last, weights_only=True))
        optimizer.load_state_dict(torch.load(last.with_suffix(".optim.pt"), weights_only=True))
    writer = None
    if tensorboard:
        from torch.utils.tensorboard import SummaryWriter

        writer = SummaryWriter(str(run / "tb"))
    per_iteration = len(recipe.episodes(0))
    bar = tqdm(total=recipe.iterations * per_iteration, initial=start * per_iteration, unit="ep",
               desc="DAgger", disable=not progress, dynamic_ncols=True)
    done: list[Progress] = []
    try:
        for i in range(start, recipe.iterations):
            t0 = time.perf_counter()
            beta = recipe.beta.at(i) if card is not None else 1.0
            student = weights(model) if card is not None else None
            tasks = [RolloutTask(d, s, beta, recipe.max_steps, recipe.perception, recipe.observation, student,
                                 card.to_json() if card is not None else None) for d, s in recipe.episodes(i)]
            flown = []
            for r in _rollouts(tasks, workers):
                flown.append(r)
                bar.update()
                bar.set_postfix_str(f"iteration {i} beta {beta:.3g}: {r.distribution} "
                                    f"{'kept' if r.kept else 'lost'} @ {len(r.labels)}")
            obs = np.concatenate([r.observations for r in flown])
            lab = np.concatenate([r.labels for r in flown])
            (run / "data").mkdir(exist_ok=True)
            np.savez(run / "data" / f"iter_{i:02d}.npz", observations=obs, labels=lab)
            if card is None:
                card = _card(recipe, *standardisation(obs), i)
            mean, std = np.asarray(card.mean, dtype=np.float32), np.asarray(card.std, dtype=np.float32)
            with torch.no_grad():
                x = torch.from_numpy((obs - mean) / std)
                onpolicy = float(torch.nn.functional.mse_loss(model(x), torch.from_numpy(lab)))
            observations.append(obs)
            labels.append(lab)
            loss = fit(model, optimizer, np.concatenate(observations), np.concatenate(labels), mean, std,
                       recipe.fit.epochs, recipe.fit.batch_size, recipe.seed * 1000 + i)
            path = student_path(run, i)
            card = export(model, _card(recipe, card.mean, card.std, i), path)
            torch.save(optimizer.state_dict(), path.with_suffix(".optim.pt"))
            steps = sum(len(r.labels) for r in flown)
            p = Progress(i, beta, len(flown), sum(r.kept for r in flown),
                         sum(r.student_steps for r in flown) / steps, sum(map(len, labels)), onpolicy, loss,
                         sum(r.expert_failures for r in flown), time.perf_counter() - t0)
            _append_progress(run, p)
            done.append(p)
            if writer is not None:
                for k in ("beta", "kept", "student_step_fraction", "samples", "onpolicy_loss", "loss", "wall_s"):
                    writer.add_scalar(f"dagger/{k}", getattr(p, k), i)
                writer.flush()
    finally:
        bar.close()
        if writer is not None:
            writer.close()
    return done

