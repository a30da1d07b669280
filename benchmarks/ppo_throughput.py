"""PPO training throughput (env steps per second, rollouts and updates together) per vectorisation.

    python benchmarks/ppo_throughput.py [--steps 16384] [--perception projected]

Runs SB3 PPO with the training setup of ``studies/training/ppo_setup.py`` for ``--steps`` after one
warm-up rollout, for DummyVecEnv and SubprocVecEnv at several env counts, torch at one thread
in the learner (the MLP is too small to gain from more). Prints a table and the projected time
for 1.5e6 steps. ``studies/train_ppo.py`` defaults to DummyVecEnv with 2 envs, one core per run, so
that two training seeds run side by side on a 2-core machine; a single run is about 6 % faster in a
SubprocVecEnv of 4 (``--vec-env subproc --n-envs 4``).
"""

from __future__ import annotations

import argparse
import dataclasses
import time

import torch
from stable_baselines3 import PPO

from studies.training.ppo_setup import TrainingSetup, make_vec


def measure(setup: TrainingSetup, steps: int) -> float:
    env = make_vec(setup, setup.seed)
    model = PPO("MlpPolicy", env, seed=setup.seed, device="cpu", verbose=0, **setup.sb3.sb3_kwargs())
    warmup = setup.sb3.n_steps * setup.n_envs
    model.learn(warmup)
    t0 = time.perf_counter()
    model.learn(steps, reset_num_timesteps=False)
    rate = (model.num_timesteps - warmup) / (time.perf_counter() - t0)
    env.close()
    return rate


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--steps", type=int, default=16384)
    p.add_argument("--perception", default="projected")
    p.add_argument("--configs", default="dummy:1,dummy:2,subproc:2,subproc:4")
    args = p.parse_args()
    torch.set_num_threads(1)
    print("| vec env | envs | steps/s | 1.5e6 steps (min) |\n| --- | --- | --- | --- |")
    for item in args.configs.split(","):
        vec, n = item.split(":")
        setup = dataclasses.replace(TrainingSetup(perception=args.perception), vec_env=vec, n_envs=int(n))
        rate = measure(setup, args.steps)
        print(f"| {vec} | {n} | {rate:.0f} | {1.5e6 / rate / 60:.0f} |", flush=True)


if __name__ == "__main__":
    main()
