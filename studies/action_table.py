"""What the paper's 13 discrete actions cost a controller: each command replaced by the nearest action.

    python studies/action_table.py --controllers pid,mpc --episodes 20 > docs/results/action_table.txt

Flies each controller on the PPO selection's held-out episodes (nominal, 1000 steps, projected
perception, seeds from 10000), once as it is and once with every command replaced by the action of
the table nearest to it (Euclidean, in units of the axis limits: the env's action space). A learned
policy is confined to that table; how far a tuned controller falls when confined to it says how much
of the PPO's distance from d* the actions explain. Prints a markdown table.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from controllers.actions import action_units
from controllers.base import ControllerContext
from controllers.registry import make, resolve
from sim import ActiveTrackingEnv, EnvConfig
from studies.harness.cli import OneLineParser, run_cli
from studies.training.ppo_selection import SELECTION_MAX_STEPS, selection_seeds


def fly(name: str, discrete: bool, seeds: list[int], max_steps: int) -> tuple[int, float, float]:
    """Episodes kept to the end, mean over episodes of the average |d - d*|, median average distance."""
    config = EnvConfig(perception="projected")
    env = ActiveTrackingEnv(dataclasses.replace(config, scenario=dataclasses.replace(
        config.scenario, distribution="nominal", max_steps=max_steps)))
    table = action_units().astype(np.float32)
    sc = env.config.scenario
    kept, errors, distances = 0, [], []
    try:
        for seed in seeds:
            _, info = env.reset(seed=seed)
            controller = make(name)
            controller.reset(ControllerContext(sc.dt, env.intrinsics, sc.desired_distance, env.limits, seed))
            error = distance = 0.0
            steps = 0
            while True:
                action = env.command_to_action(controller.act(info["measurement"]))
                if discrete:
                    action = table[int(np.argmin(((table - action) ** 2).sum(axis=1)))]
                _, _, terminated, truncated, info = env.step(action)
                d = info["truth"].distance
                error, distance, steps = error + abs(d - sc.desired_distance), distance + d, steps + 1
                if terminated or truncated:
                    break
            kept += bool(truncated)
            errors.append(error / steps)
            distances.append(distance / steps)
    finally:
        env.close()
    return kept, float(np.mean(errors)), float(np.median(distances))


def main() -> int:
    p = OneLineParser(prog="action_table.py", description=__doc__.split("\n\n")[0])
    p.add_argument("--controllers", default="pid,mpc", help="comma-separated controllers (default: pid,mpc)")
    p.add_argument("--episodes", type=int, default=20, help="held-out episodes (default: 20, the selection's)")
    p.add_argument("--max-steps", type=int, default=SELECTION_MAX_STEPS, help="step limit (default: 1000)")
    args = p.parse_args()
    if args.episodes < 1 or args.max_steps < 1:
        raise ValueError(f"--episodes {args.episodes} / --max-steps {args.max_steps} are invalid: allowed >= 1")
    controllers = [c.strip() for c in args.controllers.split(",") if c.strip()]
    for name in controllers:
        resolve(name)
    seeds = selection_seeds(args.episodes)
    print(f"nominal, {args.episodes} held-out episodes of up to {args.max_steps} steps (seeds {seeds[0]}-{seeds[-1]}), "
          "projected perception\n")
    print("| controller | commands | kept to the end | mean \\|d - d*\\| (m) | median average distance (m) |")
    print("| --- | --- | --- | --- | --- |")
    for name in controllers:
        for discrete in (False, True):
            kept, error, distance = fly(name, discrete, seeds, args.max_steps)
            label = "nearest of the 13 actions" if discrete else "its own"
            print(f"| {name} | {label} | {kept}/{len(seeds)} | {error:.2f} | {distance:.2f} |")
    return 0


if __name__ == "__main__":
    run_cli("action_table.py", main)
