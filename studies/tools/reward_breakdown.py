"""What each controller earns under the training reward: return and mean reward terms per step.

    chasebench reward-breakdown --controllers pid,ppo --episodes 25

Flies the PPO training conditions (nominal, 500-step episodes, projected perception, seeds apart
from the case studies' by default) and sums the env's reward terms (R_a alignment, R_t distance,
R_c continuity) from each episode's per-step log. A policy that beats the PID on return but not on
the case-study metrics is optimising something the metrics do not reward.
"""

from __future__ import annotations

import tempfile
from pathlib import Path

import numpy as np

from studies.harness import episode_log
from studies.harness.cli import OneLineParser, add_override_args, run_cli, study_selection


def parser() -> OneLineParser:
    p = OneLineParser(prog="reward_breakdown.py", description=__doc__.split("\n\n")[0])
    p.add_argument("--controllers", default="pid,ppo", help="comma-separated controllers (default: pid,ppo)")
    p.add_argument("--episodes", type=int, default=25, help="episodes per controller (default: 25)")
    p.add_argument("--max-steps", type=int, default=500, help="step limit (default: 500, as in training)")
    p.add_argument("--seed", type=int, default=5000, help="episode i uses seed SEED+i (default: 5000)")
    p.add_argument("--workers", type=int, default=0, help="worker processes (default: one per core)")
    add_override_args(p)
    return p


def main(argv: list[str] | None = None) -> int:
    args = parser().parse_args(argv)
    from studies.harness.run import run_study
    from studies.harness.spec import StudySpec

    controllers, env, overrides = study_selection(args.controllers, args.config, args.overrides)
    spec = StudySpec(controllers=controllers, episodes=args.episodes, max_steps=args.max_steps, seed=args.seed,
                     workers=args.workers, env=env, controller_config=overrides, save_episodes="all")
    with tempfile.TemporaryDirectory() as tmp:
        res = run_study(spec, Path(tmp), progress=False)
        print(f"nominal, {args.episodes} episodes of up to {args.max_steps} steps, seeds {args.seed}-"
              f"{args.seed + args.episodes - 1}, projected perception (means over episodes)\n")
        print("| controller | return | length | R_a per step | R_t per step | R_c per step | avg distance (m) |")
        print("| --- | --- | --- | --- | --- | --- | --- |")
        for name in controllers:
            rows = []
            for r in res.of(name):
                log = episode_log.load(Path(tmp) / "episodes" / episode_log.file_name(name, r.episode))
                terms = log["reward_terms"][1:]
                rows.append((terms.sum(), len(terms), *terms.mean(axis=0), r.metrics["avg_distance"]))
            m = np.mean(rows, axis=0)
            print(f"| {name} | {m[0]:.0f} | {m[1]:.0f} | {m[2]:.3f} | {m[3]:.3f} | {m[4]:.3f} | {m[5]:.1f} |")
    return 0


if __name__ == "__main__":
    run_cli("reward_breakdown.py", main)
