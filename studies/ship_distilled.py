"""Ship the student a distillation run's selection chose, as the package's ``distilled`` policy.

    python studies/ship_distilled.py runs/distilled                    # to controllers/data/distilled_policy.pt
    python studies/ship_distilled.py runs/distilled --dest /tmp/s.pt   # anywhere else (a trial, a test)

Reads the chosen iteration's tensors (never unpickled), writes them and a card that adds the
selection to the run's training record; beside the shipped policy, ``distilled_training/`` keeps the
run's progress.csv and selection.json. The recipe is in the card and in ``studies/distill/recipes/``.
"""

from __future__ import annotations

from pathlib import Path

from studies.harness.cli import OneLineParser, run_cli


def parser() -> OneLineParser:
    p = OneLineParser(prog="ship_distilled.py", description=__doc__.split("\n\n")[0])
    p.add_argument("run", type=Path, help="a run folder that evaluate_distilled.py has chosen in")
    p.add_argument("--dest", type=Path, help="where the .pt goes, its card beside it "
                                             "(default: controllers/data/distilled_policy.pt)")
    return p


def main(argv: list[str] | None = None) -> int:
    args = parser().parse_args(argv)
    from studies.distill.shipping import ship

    dest = ship(args.run, args.dest)
    print(f"shipped {args.run} to {dest} and {dest.with_suffix('.json').name}")
    return 0


if __name__ == "__main__":
    run_cli("ship_distilled.py", main)
