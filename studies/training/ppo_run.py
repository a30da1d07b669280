"""One PPO training run: SB3's PPO on the tracking env, the selection evaluations, checkpoints and
resume, and the selected checkpoint exported as the run's policy (``studies/train_ppo.py`` is its
command line; the options it reads are that parser's)."""


from __future__ import annotations

import csv
import json
import os
import re
import sys
import time
from pathlib import Path
from typing import Any

from controllers.atomic_files import dump_yaml, write_text_atomic
from controllers.policy_file import read_state_dict
from controllers.typed_config import ConfigError, to_dict
from studies.harness.cli import collect_overrides, output_folder
from studies.harness.content_hash import CheckpointLedger, sha256_file
from studies.training.policy_export import export_policy
from studies.training.ppo_selection import SCORE_HEADER, SelectionScore, evaluate, evaluation_config, read_scores
from studies.training.ppo_setup import (
    TrainingSetup,
    checkpoint_normalization,
    checkpoint_path,
    initial_weights,
    load_setup,
    make_vec,
    normalization_state,
    recipe,
    restore_normalization,
    versions,
)
from studies.training.selection_protocol import (
    check_bar,
    selection_seeds,
)

CHECKPOINT = re.compile(r"ppo_(\d+)_steps\.zip$")
TRAIN_SEED_BASE = 1_000_000  # training env i of seed s starts at 1e6 + 1000 s + i: apart from every study's seeds


def newest_checkpoint(folder: Path) -> Path | None:
    found = [(int(m.group(1)), p) for p in folder.glob("ppo_*_steps.zip") if (m := CHECKPOINT.search(p.name))]
    return max(found)[1] if found else None


def _resumed(checkpoint: Path, env: Any, setup: TrainingSetup) -> Any:
    """The run's model at ``checkpoint`` without unpickling anything: a fresh PPO of the setup, its
    network and optimiser state from the zip's ``.pth`` tensors (SB3's ``set_parameters`` reads them
    with ``weights_only=True``), and its step and update counters from the plain JSON of ``data``
    (whose serialized objects, spaces and schedules, are rebuilt from the setup instead)."""
    import zipfile

    from stable_baselines3 import PPO

    model = PPO("MlpPolicy", env, seed=setup.seed, device="cpu", verbose=0, **setup.sb3.sb3_kwargs())
    model.set_parameters(str(checkpoint), exact_match=True, device="cpu")
    with zipfile.ZipFile(checkpoint) as z:
        data = json.loads(z.read("data").decode())
    model.num_timesteps, model._n_updates = int(data["num_timesteps"]), int(data["_n_updates"])
    return model


def _setup_from_args(args: Any) -> TrainingSetup:
    overrides = collect_overrides(args.config, args.overrides)
    unknown = sorted(set(overrides) - {"sb3", "training", "env"})
    if unknown:
        hint = " (the PPO hyperparameters are sb3.*; ppo.* is the controller's config in a study)" \
            if unknown[0] == "ppo" else ""
        raise ConfigError(f"override section {unknown[0]!r} is unknown: allowed sb3, training, env{hint}")
    sb3, training = recipe(args.recipe, overrides)
    init, digest = "", ""
    if args.init is not None:
        read_state_dict(args.init)  # a clear error now for a file that is missing or holds no tensors
        init, digest = str(args.init), sha256_file(args.init)
    return TrainingSetup(perception=args.perception, seed=args.seed, n_envs=args.n_envs, vec_env=args.vec_env,
                         recipe=args.recipe, sb3=sb3, training=training, env=overrides.get("env", {}),
                         init=init, init_sha256=digest)


def _initialised(model: Any, setup: TrainingSetup) -> None:
    """``--init``'s tensors into a fresh model, checked against the hash the setup recorded."""
    path = Path(setup.init)
    if not path.is_file() or sha256_file(path) != setup.init_sha256:
        raise ConfigError(f"--init {path} is missing or changed since the run began (sha256 "
                          f"{setup.init_sha256[:12]}...): restore that file to start the run")
    initial_weights(model, path)


def _load_setup(out: Path) -> TrainingSetup:
    if not (out / "setup.yaml").is_file():
        raise ConfigError(f"--resume: {out / 'setup.yaml'} is missing: {out} is not a training run folder")
    return load_setup(out)


def _step_of(row: str) -> int | None:
    """The timesteps column of a log row; None for a row cut short by a crash."""
    try:
        return int(float(row.split(",")[0])) if row.endswith("\n") else None
    except ValueError:
        return None


class _Logs:
    """episodes.csv / evaluations.csv, appended as training goes (they survive a resume)."""

    def __init__(self, out: Path) -> None:
        self.episodes = out / "episodes.csv"
        self.evaluations = out / "evaluations.csv"
        for path, header in ((self.episodes, ("timesteps", "reward", "length")),
                             (self.evaluations, SCORE_HEADER)):
            if not path.exists():
                path.write_text(",".join(header) + "\n")

    def truncate(self, timesteps: int) -> None:
        """Drop rows logged after ``timesteps`` (by a run stopped past the checkpoint resumed from)."""
        for path in (self.episodes, self.evaluations):
            lines = path.read_text().splitlines(keepends=True)
            kept = [lines[0]] + [ln for ln in lines[1:] if (step := _step_of(ln)) is not None and step <= timesteps]
            if len(kept) != len(lines):
                write_text_atomic(path, "".join(kept))

    @staticmethod
    def append(path: Path, row: tuple[float, ...]) -> None:
        with path.open("a", newline="") as f:
            csv.writer(f).writerow(row)

    def scores(self) -> list[SelectionScore]:
        return read_scores(self.evaluations)


class _Run:
    """What the callbacks share: the folder, the env (for its normalisation) and the logs."""

    def __init__(self, setup: TrainingSetup, out: Path, args: Any, env: Any, logs: _Logs) -> None:
        self.setup, self.out, self.args, self.env, self.logs = setup, out, args, env, logs
        self.eval_config = evaluation_config(setup.env_config(), args.eval_max_steps)
        self.seeds = selection_seeds(args.eval_episodes)

    def save_checkpoint(self, model: Any) -> Path:
        path = checkpoint_path(self.out, model.num_timesteps)
        path.parent.mkdir(parents=True, exist_ok=True)
        model.save(path)
        state = normalization_state(self.env)
        write_text_atomic(path.with_suffix(".json"), json.dumps({"normalization": state}) + "\n")
        CheckpointLedger(path.parent).record(path, path.with_suffix(".json"))
        return path

    def evaluate(self, model: Any) -> SelectionScore:
        """Checkpoint the model, then score its deterministic policy with the frozen normalisation."""
        import numpy as np

        self.save_checkpoint(model)
        norm = checkpoint_normalization(checkpoint_path(self.out, model.num_timesteps))
        policy = model.policy

        def choose(obs: np.ndarray) -> int:
            x = norm.apply(obs) if norm is not None else obs
            return int(policy.predict(x, deterministic=True)[0])

        score = evaluate(choose, self.eval_config, self.seeds, model.num_timesteps, self.setup.training.yaw_fraction)
        self.logs.append(self.logs.evaluations, score.row())
        return score


def _callbacks(run: _Run, segments: Segments) -> list[Any]:
    from stable_baselines3.common.callbacks import BaseCallback

    logs, args = run.logs, run.args

    class EpisodeLog(BaseCallback):
        def _on_step(self) -> bool:
            for info in self.locals["infos"]:
                if "episode" in info:
                    ret = info.get("task_return", info["episode"]["r"])
                    logs.append(logs.episodes, (self.num_timesteps, round(ret, 4), info["episode"]["l"]))
            return True

    class Periodic(BaseCallback):
        """Selection evaluations every --eval-every steps, checkpoints every --checkpoint-every."""

        def _init_callback(self) -> None:
            start = self.model.num_timesteps  # a resumed run starts past 0
            self.next_eval = _next(start, args.eval_every)
            self.next_checkpoint = _next(start, args.checkpoint_every)

        def _on_step(self) -> bool:
            n = self.num_timesteps
            if n >= self.next_eval:
                run.evaluate(self.model)
                self.next_eval = _next(n, args.eval_every)
            if n >= self.next_checkpoint:
                run.save_checkpoint(self.model)
                segments.update(n)
                self.next_checkpoint = _next(n, args.checkpoint_every)
            return True

    return [EpisodeLog(), Periodic()]


def _next(timesteps: int, every: int) -> float:
    return (timesteps // every + 1) * every if every > 0 else float("inf")


def _check_args(args: Any) -> None:
    for flag, value in (("--steps", args.steps), ("--checkpoint-every", args.checkpoint_every),
                        ("--eval-episodes", args.eval_episodes), ("--eval-max-steps", args.eval_max_steps)):
        if value < 1:
            raise ConfigError(f"{flag} {value} is invalid: allowed >= 1")
    if args.eval_every < 0:
        raise ConfigError(f"--eval-every {args.eval_every} is invalid: allowed >= 0 (0 = only at the end)")
    check_bar(args.selection_bar, "--selection-bar")


def train(args: Any) -> dict[str, Any]:
    import torch
    from stable_baselines3 import PPO
    from stable_baselines3.common.logger import configure

    torch.set_num_threads(1)  # the MLP is too small to gain from threads; the env workers need the cores
    out = output_folder(args.out)
    _check_args(args)
    if args.resume:
        setup = _load_setup(out)
        checkpoint = newest_checkpoint(out / "checkpoints")
    else:
        setup = _setup_from_args(args)
        if (out / "setup.yaml").exists():
            raise ConfigError(f"--out {out} already holds a training run: add --resume or pick another folder")
        checkpoint = None
    if args.resume and checkpoint is None:
        print(f"--resume: no checkpoint in {out / 'checkpoints'} yet: starting over from step 0", flush=True)
    out.mkdir(parents=True, exist_ok=True)
    if not args.resume:
        dump_yaml(to_dict(setup), out / "setup.yaml")
    logs = _Logs(out)
    env = make_vec(setup, TRAIN_SEED_BASE + 1000 * setup.seed)
    if checkpoint is not None:
        CheckpointLedger(checkpoint.parent).verify(checkpoint, checkpoint.with_suffix(".json"))
        model = _resumed(checkpoint, env, setup)
        restore_normalization(env, json.loads(checkpoint.with_suffix(".json").read_text())["normalization"])
        print(f"resuming from {checkpoint} at {model.num_timesteps} steps", flush=True)
    else:
        model = PPO("MlpPolicy", env, seed=setup.seed, device="cpu", verbose=0, **setup.sb3.sb3_kwargs())
        if setup.init:
            _initialised(model, setup)
    formats = ["csv"] if args.no_tensorboard else ["csv", "tensorboard"]
    model.set_logger(configure(str(out / f"progress_{model.num_timesteps}"), formats))
    remaining = args.steps - model.num_timesteps
    logs.truncate(model.num_timesteps)
    segments = Segments(out, model.num_timesteps, checkpoint)
    run = _Run(setup, out, args, env, logs)
    if setup.init and checkpoint is None:
        run.evaluate(model)
    if remaining > 0:
        model.learn(remaining, callback=_callbacks(run, segments), progress_bar=not args.quiet,
                    reset_num_timesteps=checkpoint is None)
    if not any(s.timesteps == model.num_timesteps for s in logs.scores()):
        run.evaluate(model)
    env.close()
    every = segments.update(model.num_timesteps)
    wall = segments.current["wall_s"]
    selected = _ship_selected(setup, out, logs, every, args.selection_bar)
    from studies.figures.learning_curves import learning_curves

    learning_curves([(f"seed {setup.seed}", out)], out / "learning_curves.png")
    return {"timesteps": model.num_timesteps, "segment_wall_s": wall, "selected": selected,
            "total_wall_s": sum(s["wall_s"] for s in every)}


def _ship_selected(setup: TrainingSetup, out: Path, logs: _Logs, segments: list[dict[str, Any]],
                   bar: float) -> SelectionScore:
    """policy.pt and policy.json from the best-scoring evaluated checkpoint (the earliest of ties),
    each written whole under a temporary name and then renamed."""
    scores = logs.scores()
    best = max(scores, key=lambda s: (s.key(bar), -s.timesteps))
    source = checkpoint_path(out, best.timesteps)
    command = "python studies/train_ppo.py " + " ".join(sys.argv[1:])
    card = setup.card({
        "command": command, "seed": setup.seed, "timesteps": scores[-1].timesteps, "setup": to_dict(setup),
        "selection": {"protocol": f"deterministic policy, nominal, {setup.perception} perception, seeds from 10000, "
                                  f"most episodes kept to the "
                                  f"end up to {bar:g} of them, then lowest mean |d - d*|; the earliest of ties",
                      "bar": bar,
                      "seeds": [selection_seeds(best.episodes)[0], selection_seeds(best.episodes)[-1]],
                      "selected": dict(zip(SCORE_HEADER, best.row(), strict=True)), "evaluations": len(scores)},
        "wall_s": round(sum(s["wall_s"] for s in segments), 1), "segments": segments, "versions": versions(),
        "machine": f"{os.cpu_count()} CPU cores",
    }, checkpoint_normalization(source))
    export_policy(source, out / "policy.pt", card)
    return best


class Segments:
    """segments.json: one entry per training process, rewritten at every checkpoint, so the wall
    time of a run stopped and resumed is the sum of its segments up to the checkpoints it used."""

    def __init__(self, out: Path, start_timesteps: int, checkpoint: Path | None) -> None:
        self.path = out / "segments.json"
        done = json.loads(self.path.read_text()) if self.path.exists() else []
        # a segment past the checkpoint we resume from did work that is thrown away: count it up to there
        self.previous = [dict(s, until_timesteps=min(s["until_timesteps"], start_timesteps)) for s in done
                         if s.get("from_timesteps", 0) < start_timesteps or not start_timesteps]
        self.current = {"from_timesteps": start_timesteps, "until_timesteps": start_timesteps, "wall_s": 0.0,
                        "resumed_from": checkpoint.name if checkpoint else None}
        self.t0 = time.perf_counter()

    def update(self, timesteps: int) -> list[dict[str, Any]]:
        self.current.update(until_timesteps=timesteps, wall_s=round(time.perf_counter() - self.t0, 1))
        every = [*self.previous, self.current]
        write_text_atomic(self.path, json.dumps(every, indent=2) + "\n")
        return every


