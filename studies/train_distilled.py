"""Train the distilled student with DAgger from the privileged oracle.

    python studies/train_distilled.py --out runs/distilled                 # the shipped recipe
    python studies/train_distilled.py --out runs/distilled --resume        # continue after a stop
    python studies/train_distilled.py --out runs/d1 --set iterations=4 --set fit.epochs=3

Writes into --out the run folder described in ``studies/distill/dagger.py`` (the data set, a student
and its card after every iteration, progress.csv, TensorBoard logs). Recipes:
``studies/distill/recipes/*.yaml``; ``--set KEY=VALUE`` overrides one of its values. Then
``studies/evaluate_distilled.py`` chooses a student by the recipe's selection rule and
``studies/ship_distilled.py`` ships it.
"""

from __future__ import annotations

from pathlib import Path

from studies.harness.cli import OneLineParser, run_cli


def parser() -> OneLineParser:
    from studies.distill.recipe import DEFAULT_RECIPE

    p = OneLineParser(prog="train_distilled.py", description=__doc__.split("\n\n")[0])
    p.add_argument("--out", type=Path, default=Path("runs") / "distilled", help="run folder (default: runs/distilled)")
    p.add_argument("--recipe", default=DEFAULT_RECIPE,
                   help=f"a recipe's name (studies/distill/recipes/NAME.yaml) or a .yaml path "
                        f"(default: {DEFAULT_RECIPE})")
    p.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE",
                   help="override a recipe value, e.g. iterations=4 or fit.epochs=3 (repeatable)")
    p.add_argument("--workers", type=int, default=2, help="rollout processes (default: 2; results do not depend on it)")
    p.add_argument("--resume", action="store_true", help="continue the run in --out after its last finished iteration")
    p.add_argument("--no-tensorboard", action="store_true", help="skip the TensorBoard logs")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    return p


def main(argv: list[str] | None = None) -> int:
    args = parser().parse_args(argv)
    from controllers.typed_config import ConfigError, parse_overrides
    from studies.distill.dagger import train
    from studies.distill.recipe import load_recipe

    if args.workers < 1:
        raise ConfigError(f"--workers={args.workers} is invalid: allowed >= 1")
    recipe = load_recipe(args.recipe, parse_overrides(args.overrides))
    flown = train(recipe, args.out, args.workers, args.resume, not args.quiet, not args.no_tensorboard)
    for p in flown:
        print(f"iteration {p.iteration}: beta {p.beta:.3g}, kept {p.kept}/{p.episodes}, "
              f"{p.samples} samples, loss {p.loss:.4g} ({p.wall_s:.0f} s)")
    print(f"students in {args.out / 'students'}; choose one with studies/evaluate_distilled.py {args.out}")
    return 0


if __name__ == "__main__":
    run_cli("train_distilled.py", main, on_interrupt="finished iterations are kept: add --resume to continue")
