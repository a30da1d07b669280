"""Choose a distillation run's student by its recipe's selection rule, on the selection seeds.

    python studies/evaluate_distilled.py runs/distilled

The last ``selection.candidates`` iterations' students each fly ``selection.episodes`` episodes per
selection distribution, with the recipe's perception, from ``selection.seed`` (50000 in the shipped
recipe: apart from the case-study seeds 0-99 and the held-out seeds 40000-40099); the rule is in
``studies/distill/recipe.py``. Scores and the choice go to the run's ``selection.json``; then
``studies/ship_distilled.py`` ships the choice.
"""

from __future__ import annotations

from pathlib import Path

from studies.harness.cli import OneLineParser, run_cli


def parser() -> OneLineParser:
    p = OneLineParser(prog="evaluate_distilled.py", description=__doc__.split("\n\n")[0])
    p.add_argument("run", type=Path, help="a run folder of studies/train_distilled.py")
    p.add_argument("--workers", type=int, default=2, help="study processes (default: 2; scores do not depend on it)")
    p.add_argument("--quiet", action="store_true", help="no progress bars")
    return p


def main(argv: list[str] | None = None) -> int:
    args = parser().parse_args(argv)
    from controllers.typed_config import ConfigError
    from studies.distill.selection import select

    if args.workers < 1:
        raise ConfigError(f"--workers={args.workers} is invalid: allowed >= 1")
    best, scores = select(args.run, args.workers, not args.quiet)
    for sc in scores:
        kept = ", ".join(f"{d} {n}" for d, n in sc.kept.items())
        err = ", ".join(f"{v:.2f}" for v in sc.median_range_error.values())
        print(f"iteration {sc.iteration}: kept {kept}; median |d - d*| {err} m"
              f"{'  <- chosen' if sc is best else ''}")
    print(f"chose iteration {best.iteration}: ship it with studies/ship_distilled.py {args.run}")
    return 0


if __name__ == "__main__":
    run_cli("evaluate_distilled.py", main)
