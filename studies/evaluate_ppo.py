"""Fly training runs' candidate checkpoints on an experiment's selection seeds, choose one, record it in the file.

    python studies/evaluate_ppo.py my_recipe runs/my_recipe_s0 runs/my_recipe_s1 runs/my_recipe_s2
    python studies/evaluate_ppo.py results/experiments/my_recipe.yaml runs/my_s0 --candidates 3 --heldout confirmation

The experiment file (``results/experiments/<name>.yaml``) gives the selection seeds (``seeds.selection``,
``[first, last]``), the rule (``selection.bar``: episodes kept count up to that fraction, then the
lowest mean |d - d*|; the earliest step wins ties) and the episode length (``selection.max_steps``).
Each run's ``--candidates`` best checkpoints by its own training score, and a fine-tune's start, are
flown again; the chosen one, with ``--heldout SET``, is also flown on ``seeds.evaluation.SET``. The
flights, the choice and a one-line headline are written into the file's ``result.evaluation``, each
run folder relative to ``--root`` (absolute when outside it); ``studies/ship_policy.py`` ships the choice.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from studies.harness.cli import OneLineParser, run_cli

ROOT = Path(__file__).resolve().parents[1]
DEFAULT_MAX_STEPS = 1000  # the case studies' episode length, for a file whose rule names none


def parser() -> OneLineParser:
    p = OneLineParser(prog="evaluate_ppo.py", description=__doc__.split("\n\n")[0])
    p.add_argument("experiment", help="an experiment's name (results/experiments/NAME.yaml) or its file's path")
    p.add_argument("runs", nargs="+", type=Path, help="training run folders (train_ppo.py --out)")
    p.add_argument("--candidates", type=int, default=1,
                   help="checkpoints per run, best first by the run's own score (default: 1; a fine-tune's "
                        "start is always one)")
    p.add_argument("--heldout", metavar="SET", help="also fly the chosen one on seeds.evaluation.SET")
    p.add_argument("--episodes", type=int, help="fly only the first N selection (and held-out) seeds: a smoke test")
    p.add_argument("--max-steps", type=int, help="episode length, >= 1 (default: the file's selection.max_steps, "
                                                  "else 1000)")
    p.add_argument("--root", type=Path, default=ROOT, help="where results/experiments is (default: this repository)")
    return p


def _selection(doc: dict[str, Any], where: Path) -> dict[str, Any]:
    from controllers.typed_config import ConfigError

    rule = doc.get("selection")
    if not isinstance(rule, dict) or "bar" not in rule:
        raise ConfigError(f"{where} has no selection.bar: allowed an experiment file with a selection rule "
                          "(selection: {bar: 0.6, max_steps: 1000})")
    return rule


def main(argv: list[str] | None = None) -> int:
    args = parser().parse_args(argv)
    from controllers.typed_config import ConfigError
    from studies.reporting.experiment_fields import seed_range
    from studies.reporting.experiments import read_experiment, resolve, write_experiment
    from studies.training.checkpoint_evaluation import (
        candidates,
        check_apart,
        chosen,
        fly,
        recorded_path,
        score_record,
    )

    for flag, value in (("--max-steps", args.max_steps), ("--episodes", args.episodes)):
        if value is not None and value < 1:
            raise ConfigError(f"{flag} {value} is invalid: allowed 1 or more")
    path = resolve(args.experiment, args.root)
    doc = read_experiment(path)
    rule = _selection(doc, path)
    bar = float(rule["bar"])
    max_steps = args.max_steps if args.max_steps is not None else int(rule.get("max_steps", DEFAULT_MAX_STEPS))
    selection = seed_range(doc["seeds"]["selection"], f"{path}: seeds.selection")
    if not selection:
        raise ConfigError(f"{path} has no selection seeds: allowed seeds.selection [first, last] to fly candidates on")
    evaluation = doc["seeds"]["evaluation"] or {}
    if args.heldout is not None and args.heldout not in evaluation:
        raise ConfigError(f"--heldout {args.heldout!r} is invalid: allowed {', '.join(evaluation) or 'none'} "
                          f"(seeds.evaluation of {path})")
    heldout = seed_range(evaluation[args.heldout], f"{path}: seeds.evaluation.{args.heldout}") if args.heldout else []
    if "case_study" in evaluation:
        check_apart(selection, seed_range(evaluation["case_study"], f"{path}: seeds.evaluation.case_study"),
                    heldout=heldout)
    else:
        check_apart(selection, heldout=heldout)
    if args.episodes is not None:
        selection, heldout = selection[: args.episodes], heldout[: args.episodes]
    pool = [c for run in args.runs for c in candidates(run, args.candidates, bar)]
    scored = []
    for c in pool:
        score = fly(c, selection, max_steps)
        scored.append((c, score))
        print(f"{c.label}: kept {score.kept}/{score.episodes}, mean |d - d*| {score.mean_abs_error:.2f} m", flush=True)
    best, best_score = chosen(scored, bar)
    record: dict[str, Any] = {
        "runs": [recorded_path(r, args.root) for r in args.runs], "selection_seeds": [selection[0], selection[-1]],
        "max_steps": max_steps, "bar": bar, "candidates": [score_record(c, s, args.root) for c, s in scored],
        "chosen": score_record(best, best_score, args.root)}
    headline = (f"chose {best.label}: kept {best_score.kept}/{best_score.episodes}, mean |d - d*| "
                f"{best_score.mean_abs_error:.2f} m on the selection seeds")
    if heldout:
        held = fly(best, heldout, max_steps)
        record["heldout"] = {"set": args.heldout, "seeds": [heldout[0], heldout[-1]],
                             **score_record(best, held, args.root)}
        headline += f"; {args.heldout} {held.kept}/{held.episodes} ({held.mean_abs_error:.2f} m)"
    doc["result"] = {**doc["result"], "evaluation": record, "headline": headline}
    write_experiment(path, doc)
    print(f"{path}: {headline}")
    return 0


if __name__ == "__main__":
    run_cli("evaluate_ppo.py", main)
