"""Train the PPO neuro-controller on the active-tracking env with the paper's 13 discrete actions.

    python studies/train_ppo.py --out runs/ppo --seed 0                   # the shipped recipe, 1e6 steps
    python studies/train_ppo.py --out runs/ppo_paper --recipe paper       # the paper's text
    python studies/train_ppo.py --out runs/ppo --resume                   # continue from the newest checkpoint

Writes into --out: setup.yaml (everything the run depends on), checkpoints/ (at every
evaluation and every --checkpoint-every steps: the SB3 zip and, beside it, the normalisation
statistics as JSON; ledger.json holds their sha256, and --resume loads only a checkpoint that
matches it, reading its tensors and counters, never unpickling), progress_*.csv (SB3's update log: entropy,
approx_kl, clip fraction, ...), tb/ (TensorBoard), episodes.csv (training episodes) and
evaluations.csv (the selection evaluations: ``studies/training/ppo_selection.py``), learning_curves.png,
and at the end policy.pt (the network's tensors only, ``controllers.policy_file``) with its model
card policy.json: the **selected** checkpoint (most episodes kept up to --selection-bar, then closest to d*),
not the last one. Recipes: ``studies/training/recipes/*.yaml``; hyperparameters:
``studies/training/ppo_setup.py``; change them with --set sb3.ent_coef=0.01 (SB3's PPO
hyperparameters), --set training.shaping=0, the env with --set env.wind.enabled=false.
"""

from __future__ import annotations

from pathlib import Path

from sim.front_end_names import FRONT_ENDS
from studies.harness.cli import OneLineParser, add_override_args, run_cli
from studies.training.ppo_recipes import DEFAULT_RECIPE, VEC_ENV_NAMES, recipe_names
from studies.training.selection_protocol import SELECTION_BAR, SELECTION_EPISODES, SELECTION_MAX_STEPS


def parser() -> OneLineParser:
    p = OneLineParser(prog="train_ppo.py", description=__doc__.split("\n\n")[0])
    p.add_argument("--out", type=Path, default=Path("runs") / "ppo", help="run folder (default: runs/ppo)")
    p.add_argument("--steps", type=int, default=1_000_000, help="total environment steps (default: 1e6)")
    p.add_argument("--seed", type=int, default=0, help="seed of the policy and of the training envs (default: 0)")
    p.add_argument("--recipe", default=DEFAULT_RECIPE, choices=recipe_names(),
                   help=f"training recipe, before --set (default: {DEFAULT_RECIPE}; see studies/training/recipes/)")
    p.add_argument("--perception", default="projected", choices=list(FRONT_ENDS),
                   help="front-end while training (default: projected; yolo trains on rendered frames)")
    p.add_argument("--n-envs", type=int, default=2,
                   help="parallel envs, each with n_steps per rollout (default: 2)")
    p.add_argument("--vec-env", default="dummy", choices=list(VEC_ENV_NAMES),
                   help="SB3 vectorisation (default: dummy: one core per run; benchmarks/ppo_throughput.py)")
    p.add_argument("--init", type=Path,
                   help="start from this policy's tensors (a .pt state dict or an SB3 .zip, read as tensors only) "
                        "instead of a fresh network: a fine-tune; step 0 is evaluated, so the start is a candidate")
    p.add_argument("--resume", action="store_true", help="continue the run in --out from its newest checkpoint")
    p.add_argument("--checkpoint-every", type=int, default=100_000, help="steps between checkpoints (default: 1e5)")
    p.add_argument("--eval-every", type=int, default=50_000,
                   help="steps between selection evaluations (default: 5e4; 0 = only at the end)")
    p.add_argument("--eval-episodes", type=int, default=SELECTION_EPISODES,
                   help=f"episodes per evaluation, seeds from 10000 (default: {SELECTION_EPISODES})")
    p.add_argument("--eval-max-steps", type=int, default=SELECTION_MAX_STEPS,
                   help=f"steps per evaluation episode (default: {SELECTION_MAX_STEPS}, as the case studies)")
    p.add_argument("--selection-bar", type=float, default=SELECTION_BAR,
                   help=f"fraction of the evaluation episodes kept beyond which only closeness to d* counts "
                        f"(default: {SELECTION_BAR}, the PID's 12 of 20; 1 = most kept first)")
    p.add_argument("--no-tensorboard", action="store_true", help="skip the TensorBoard logs")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    add_override_args(p)
    return p


def main(argv: list[str] | None = None) -> int:
    args = parser().parse_args(argv)
    from studies.training.ppo_run import train  # torch, SB3 and the simulator load only to train

    result = train(args)
    best = result["selected"]
    print(f"trained {result['timesteps']} steps in {result['segment_wall_s'] / 60:.1f} min "
          f"(run total {result['total_wall_s'] / 60:.1f} min); policy: {args.out / 'policy.pt'}, selected at "
          f"{best.timesteps} steps ({best.kept}/{best.episodes} kept, mean |d - d*| {best.mean_abs_error:.2f} m)")
    return 0


if __name__ == "__main__":
    run_cli("train_ppo.py", main, on_interrupt="checkpoints are kept: add --resume to continue from the newest")
