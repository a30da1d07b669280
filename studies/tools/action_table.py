"""What the paper's 13 discrete actions cost a controller: each command replaced by the nearest action.

    chasebench action-table --controllers pid,mpc --episodes 20 > results/benchmarks/action_table.txt
    chasebench action-table --controllers pid --episodes 40 --yaw-fractions 0.5,1.0 \
        > results/benchmarks/action_table_turns.txt

Flies each controller on the PPO selection's held-out episodes (nominal, 1000 steps, projected
perception, seeds from 10000), once as it is and once with every command replaced by the action of
the table nearest to it (Euclidean, in units of the axis limits: the env's action space). A learned
policy is confined to that table; how far a tuned controller falls when confined to it says how much
of the PPO's distance from d* the actions explain. ``--yaw-fractions`` confines it to tables whose
turns run at other fractions of the yaw-rate limit (the paper's 0.5 is 30 deg/s). Prints a markdown
table, with the episodes kept per plane of the target's sine.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from controllers.actions import PAPER_YAW_FRACTION, action_units
from controllers.base import ControllerContext
from controllers.registry import REFERENCE, make, resolve
from studies.harness.cli import OneLineParser, run_cli


@dataclass(frozen=True)
class Flown:
    kept: int
    mean_abs_error: float  # mean over episodes of the average |d - d*|
    median_distance: float  # median over episodes of the average distance
    kept_by_plane: dict[str, tuple[int, int]]  # plane -> (kept, episodes)


def fly(name: str, yaw_fraction: float | None, seeds: list[int], max_steps: int) -> Flown:
    """``name`` on one episode per seed, as it is (``yaw_fraction`` None) or with each command
    replaced by the nearest action of the table whose turns are ``yaw_fraction`` of the limit."""
    from sim.config import EnvConfig
    from sim.env import ActiveTrackingEnv

    config = EnvConfig(perception="projected")
    env = ActiveTrackingEnv(dataclasses.replace(config, scenario=dataclasses.replace(
        config.scenario, distribution="nominal", max_steps=max_steps)))
    table = None if yaw_fraction is None else action_units(1.0, yaw_fraction).astype(np.float32)
    sc = env.config.scenario
    kept, errors, distances = 0, [], []
    planes: dict[str, list[int]] = {}
    try:
        for seed in seeds:
            _, info = env.reset(seed=seed)
            plane = getattr(info["maneuver"], "plane", "other")
            controller = make(name)
            controller.reset(ControllerContext(sc.dt, env.intrinsics, sc.desired_distance, env.limits, seed))
            error = distance = 0.0
            steps = 0
            while True:
                action = env.command_to_action(controller.act(info["measurement"]))
                if table is not None:
                    action = table[int(np.argmin(((table - action) ** 2).sum(axis=1)))]
                _, _, terminated, truncated, info = env.step(action)
                d = info["truth"].distance
                error, distance, steps = error + abs(d - sc.desired_distance), distance + d, steps + 1
                if terminated or truncated:
                    break
            kept += bool(truncated)
            planes.setdefault(plane, []).append(bool(truncated))
            errors.append(error / steps)
            distances.append(distance / steps)
    finally:
        env.close()
    by_plane = {p: (sum(k), len(k)) for p, k in sorted(planes.items())}
    return Flown(kept, float(np.mean(errors)), float(np.median(distances)), by_plane)


def parser() -> OneLineParser:
    p = OneLineParser(prog="action_table.py", description=__doc__.split("\n\n")[0])
    p.add_argument("--controllers", default="pid,mpc", help="comma-separated controllers (default: pid,mpc)")
    p.add_argument("--episodes", type=int, default=20, help="held-out episodes (default: 20, the selection's)")
    p.add_argument("--max-steps", type=int, default=None,
                   help="step limit (default: the selection's, 1000)")
    p.add_argument("--yaw-fractions", default=str(PAPER_YAW_FRACTION),
                   help="comma-separated turn rates of the confining tables, in units of the yaw-rate limit "
                        "(default: 0.5, the paper's 30 deg/s)")
    return p


def main(argv: list[str] | None = None) -> int:
    args = parser().parse_args(argv)
    from sim.config import EnvConfig
    from studies.training.selection_protocol import SELECTION_MAX_STEPS, selection_seeds

    if args.max_steps is None:
        args.max_steps = SELECTION_MAX_STEPS
    if args.episodes < 1 or args.max_steps < 1:
        raise ValueError(f"--episodes {args.episodes} / --max-steps {args.max_steps} are invalid: allowed >= 1")
    fractions = yaw_fractions(args.yaw_fractions)
    controllers = [c.strip() for c in args.controllers.split(",") if c.strip()]
    for name in controllers:
        resolve(name)
        if name == REFERENCE:
            raise ValueError(f"--controllers {name} is invalid: the privileged reference flies in studies only "
                             "(it acts on the truth a study gives it); allowed a benchmark or plug-in controller")
    seeds = selection_seeds(args.episodes)
    print(f"nominal, {args.episodes} held-out episodes of up to {args.max_steps} steps (seeds {seeds[0]}-{seeds[-1]}), "
          "projected perception\n")
    print("| controller | commands | kept to the end | kept per plane | mean \\|d - d*\\| (m) "
          "| median average distance (m) |")
    print("| --- | --- | --- | --- | --- | --- |")
    limit = math.degrees(EnvConfig().scenario.limits.yaw_rate)
    for name in controllers:
        for fraction in (None, *fractions):
            flown = fly(name, fraction, seeds, args.max_steps)
            label = "its own" if fraction is None else "nearest of the 13 actions"
            if fraction is not None and fractions != (PAPER_YAW_FRACTION,):
                label += f", turns {fraction * limit:.0f} deg/s"
            planes = ", ".join(f"{p} {k}/{n}" for p, (k, n) in flown.kept_by_plane.items())
            print(f"| {name} | {label} | {flown.kept}/{len(seeds)} | {planes} | {flown.mean_abs_error:.2f} "
                  f"| {flown.median_distance:.2f} |")
    return 0


def yaw_fractions(text: str) -> tuple[float, ...]:
    """``--yaw-fractions``: numbers in (0, 1], comma-separated."""
    try:
        values = tuple(float(v) for v in text.split(",") if v.strip())
    except ValueError:
        values = ()
    if not values or not all(math.isfinite(v) and 0 < v <= 1 for v in values):
        raise ValueError(f"--yaw-fractions {text!r} is invalid: allowed comma-separated numbers in (0, 1]")
    return values


if __name__ == "__main__":
    run_cli("action_table.py", main)
