"""Train the PPO neuro-controller on the active-tracking env with the paper's 13 discrete actions.

    python studies/train_ppo.py --out runs/ppo --seed 0                   # 1.5e6 steps, projected perception
    python studies/train_ppo.py --out runs/ppo --resume                   # continue from the newest checkpoint
    python studies/train_ppo.py --out runs/ppo_yolo --perception yolo     # on rendered frames, as the paper

Writes into --out: setup.yaml (everything the run depends on), checkpoints/ (every
--checkpoint-every steps), tb/ (TensorBoard), episodes.csv and evaluations.csv (the learning
curves' data), learning_curves.png, and at the end policy.zip with its model card policy.json
(the files ``controllers/ppo.py`` loads). Hyperparameters: ``studies/ppo_setup.py``; change
them with --set ppo.ent_coef=0.01, the env with --set env.wind.enabled=false.
"""

from __future__ import annotations

import csv
import json
import os
import re
import shutil
import sys
import time
import warnings
from pathlib import Path
from typing import Any

from controllers.config import ConfigError, dump_yaml, from_dict, load_yaml, to_dict, write_text_atomic
from sim.frontends import FRONT_ENDS
from studies.cli import OneLineParser, add_override_args, collect_overrides, output_folder, run_cli
from studies.ppo_setup import VEC_ENVS, PpoHyperparameters, TrainingSetup, make_vec, versions

CHECKPOINT = re.compile(r"ppo_(\d+)_steps\.zip$")
EVAL_SEED_OFFSET = 10_000  # evaluation episodes use seeds apart from the training envs'


def parser() -> OneLineParser:
    p = OneLineParser(prog="train_ppo.py", description=__doc__.split("\n\n")[0])
    p.add_argument("--out", type=Path, default=Path("runs") / "ppo", help="run folder (default: runs/ppo)")
    p.add_argument("--steps", type=int, default=1_500_000, help="total environment steps (default: 1.5e6)")
    p.add_argument("--seed", type=int, default=0, help="seed of the policy and of env i (seed+i) (default: 0)")
    p.add_argument("--perception", default="projected", choices=list(FRONT_ENDS),
                   help="front-end while training (default: projected; yolo trains on rendered frames)")
    p.add_argument("--n-envs", type=int, default=4,
                   help="parallel envs, each with n_steps per rollout (default: 4, the fastest measured here)")
    p.add_argument("--vec-env", default="subproc", choices=list(VEC_ENVS),
                   help="SB3 vectorisation (default: subproc, the faster here: benchmarks/ppo_throughput.py)")
    p.add_argument("--resume", action="store_true", help="continue the run in --out from its newest checkpoint")
    p.add_argument("--checkpoint-every", type=int, default=100_000, help="steps between checkpoints (default: 1e5)")
    p.add_argument("--eval-every", type=int, default=50_000, help="steps between evaluations (default: 5e4; 0 = none)")
    p.add_argument("--eval-episodes", type=int, default=5, help="episodes per evaluation (default: 5)")
    p.add_argument("--no-tensorboard", action="store_true", help="skip the TensorBoard logs")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    add_override_args(p)
    return p


def newest_checkpoint(folder: Path) -> Path | None:
    found = [(int(m.group(1)), p) for p in folder.glob("ppo_*_steps.zip") if (m := CHECKPOINT.search(p.name))]
    return max(found)[1] if found else None


def _setup_from_args(args: Any) -> TrainingSetup:
    overrides = collect_overrides(args.config, args.overrides)
    unknown = sorted(set(overrides) - {"ppo", "env"})
    if unknown:
        raise ConfigError(f"override section {unknown[0]!r} is unknown: allowed ppo, env")
    ppo = from_dict(PpoHyperparameters, overrides.get("ppo", {}), "ppo")
    return TrainingSetup(perception=args.perception, seed=args.seed, n_envs=args.n_envs, vec_env=args.vec_env,
                         ppo=ppo, env=overrides.get("env", {}))


def _load_setup(out: Path) -> TrainingSetup:
    path = out / "setup.yaml"
    if not path.is_file():
        raise ConfigError(f"--resume: {path} is missing: {out} is not a training run folder")
    return from_dict(TrainingSetup, load_yaml(path), "setup")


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
                             (self.evaluations, ("timesteps", "mean_reward", "mean_length"))):
            if not path.exists():
                path.write_text(",".join(header) + "\n")

    def truncate(self, timesteps: int) -> None:
        """Drop rows logged after ``timesteps`` (by a run stopped past the checkpoint resumed from)."""
        for path in (self.episodes, self.evaluations):
            lines = path.read_text().splitlines(keepends=True)
            kept = [lines[0]] + [ln for ln in lines[1:] if _step_of(ln) is not None and _step_of(ln) <= timesteps]
            if len(kept) != len(lines):
                write_text_atomic(path, "".join(kept))

    @staticmethod
    def append(path: Path, row: tuple[float, ...]) -> None:
        with path.open("a", newline="") as f:
            csv.writer(f).writerow(row)


def _callbacks(setup: TrainingSetup, out: Path, args: Any, logs: _Logs, segments: Segments) -> list[Any]:
    import numpy as np
    from stable_baselines3.common.callbacks import BaseCallback, CheckpointCallback, EvalCallback, EveryNTimesteps

    class EpisodeLog(BaseCallback):
        def _on_step(self) -> bool:
            for info in self.locals["infos"]:
                if "episode" in info:
                    logs.append(logs.episodes, (self.num_timesteps, round(info["episode"]["r"], 4),
                                                info["episode"]["l"]))
            return True

    class Progress(BaseCallback):
        def _on_step(self) -> bool:
            segments.update(self.num_timesteps)
            return True

    class EvalLog(BaseCallback):
        def _on_step(self) -> bool:
            parent = self.parent
            logs.append(logs.evaluations, (parent.num_timesteps, round(float(parent.last_mean_reward), 4),
                                           float(np.mean(parent.evaluations_length[-1]))))
            return True

    per_env = max(1, setup.n_envs)
    callbacks: list[Any] = [EpisodeLog(),
                            CheckpointCallback(max(1, args.checkpoint_every // per_env), str(out / "checkpoints"),
                                               name_prefix="ppo"),
                            EveryNTimesteps(args.checkpoint_every, Progress())]
    if args.eval_every > 0:
        eval_env = make_vec(setup, setup.seed + EVAL_SEED_OFFSET, n_envs=1)
        callbacks.append(EvalCallback(eval_env, n_eval_episodes=args.eval_episodes,
                                      eval_freq=max(1, args.eval_every // per_env), deterministic=True,
                                      callback_after_eval=EvalLog(), log_path=str(out / "eval"), verbose=0))
    return callbacks


def train(args: Any) -> dict[str, Any]:
    import torch
    from stable_baselines3 import PPO

    # evaluation runs in-process (DummyVecEnv) while training may use SubprocVecEnv: same envs, so harmless
    warnings.filterwarnings("ignore", message="Training and eval env are not of the same type")
    torch.set_num_threads(1)  # the MLP is too small to gain from threads; the env workers need the cores
    out = output_folder(args.out)
    if args.resume:
        setup = _load_setup(out)
        checkpoint = newest_checkpoint(out / "checkpoints")
    else:
        setup = _setup_from_args(args)
        if (out / "setup.yaml").exists():
            raise ConfigError(f"--out {out} already holds a training run: add --resume or pick another folder")
        checkpoint = None
    for flag, value in (("--steps", args.steps), ("--checkpoint-every", args.checkpoint_every),
                        ("--eval-episodes", args.eval_episodes)):
        if value < 1:
            raise ConfigError(f"{flag} {value} is invalid: allowed >= 1")
    if args.eval_every < 0:
        raise ConfigError(f"--eval-every {args.eval_every} is invalid: allowed >= 0 (0 = no evaluation)")
    if args.resume and checkpoint is None:
        print(f"--resume: no checkpoint in {out / 'checkpoints'} yet: starting over from step 0", flush=True)
    out.mkdir(parents=True, exist_ok=True)
    if not args.resume:
        dump_yaml(to_dict(setup), out / "setup.yaml")
    logs = _Logs(out)
    env = make_vec(setup, setup.seed)
    tensorboard = None if args.no_tensorboard else str(out / "tb")
    if checkpoint is not None:
        model = PPO.load(checkpoint, env=env, device="cpu", tensorboard_log=tensorboard)
        print(f"resuming from {checkpoint} at {model.num_timesteps} steps", flush=True)
    else:
        model = PPO("MlpPolicy", env, seed=setup.seed, device="cpu", tensorboard_log=tensorboard, verbose=0,
                    **setup.ppo.sb3_kwargs())
    remaining = args.steps - model.num_timesteps
    logs.truncate(model.num_timesteps)
    segments = Segments(out, model.num_timesteps, checkpoint)
    if remaining > 0:
        model.learn(remaining, callback=_callbacks(setup, out, args, logs, segments), progress_bar=not args.quiet,
                    reset_num_timesteps=checkpoint is None, tb_log_name="ppo")
    env.close()
    every = segments.update(model.num_timesteps)
    wall = segments.current["wall_s"]
    _write_policy(model, setup, out, args, every)
    from studies.learning_curves import learning_curves

    learning_curves(logs.episodes, logs.evaluations, out / "learning_curves.png")
    return {"timesteps": model.num_timesteps, "segment_wall_s": wall,
            "total_wall_s": sum(s["wall_s"] for s in every)}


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


def _write_policy(model: Any, setup: TrainingSetup, out: Path, args: Any, segments: list[dict[str, Any]]) -> None:
    """policy.zip and policy.json, each written whole under a temporary name and then renamed (a crash
    between the two renames leaves the new policy beside the previous card; rerun to rewrite both)."""
    command = "python studies/train_ppo.py " + " ".join(sys.argv[1:])
    card = setup.card({
        "command": command, "seed": setup.seed, "timesteps": model.num_timesteps, "setup": to_dict(setup),
        "wall_s": round(sum(s["wall_s"] for s in segments), 1), "segments": segments, "versions": versions(),
        "machine": f"{os.cpu_count()} CPU cores",
    })
    tmp_zip, tmp_card = out / "policy.tmp.zip", out / "policy.tmp.json"
    model.save(tmp_zip)
    tmp_card.write_text(json.dumps(card.to_json(), indent=2) + "\n")
    shutil.move(tmp_zip, out / "policy.zip")
    shutil.move(tmp_card, out / "policy.json")


def main() -> int:
    args = parser().parse_args()
    result = train(args)
    print(f"trained {result['timesteps']} steps in {result['segment_wall_s'] / 60:.1f} min "
          f"(run total {result['total_wall_s'] / 60:.1f} min); policy: {args.out / 'policy.zip'}")
    return 0


if __name__ == "__main__":
    run_cli("train_ppo.py", main, on_interrupt="checkpoints are kept: add --resume to continue from the newest")
