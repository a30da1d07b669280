"""Compare PPO training runs: every run's learning curves in one figure and one table row each.

    python studies/ppo_runs.py runs/ppo_s0 runs/ppo_s1 runs/ppo_s2 --figure docs/ppo_learning_curves.png \\
        --table docs/ppo_runs.md

A row: recipe and what was changed from it, seed, steps, wall time, and the selected checkpoint
(``studies/training/ppo_selection.py``: step, episodes kept of the held-out evaluation, mean |d - d*|).
With ``--baseline`` (a case study of the PID on the held-out episodes; its ppo rows reproduce the
shipped policy's selection evaluation to the digit, a check that both fly the same episodes), a
second table scores each recipe over its seeds and marks the one that the rule of
``studies/training/recipe_choice.py`` ships.

    python studies/case_study.py --dist nominal --controllers pid,ppo --perception projected \\
        --seed 10000 --episodes 20 --out docs/results/ppo/heldout_pid

``--prior controllers/data/ppo_policy.json`` adds the runs that card's choice judged, as it recorded
them (a new machine has their results in ``docs/results/ppo/`` but not their run folders); a run
given as a folder replaces its recorded row. ``--ship controllers/data`` then copies the chosen
run's policy (``ppo_policy.pt``), its card with the choice recorded (``ppo_policy.json``) and its
training logs (``ppo_training/``) there.
"""

from __future__ import annotations

import dataclasses
import json
import shutil
import sys
from pathlib import Path
from typing import Any

from controllers.atomic_files import write_text_atomic
from controllers.typed_config import to_dict
from studies.figures.learning_curves import learning_curves, read_rows, run_bar, selected
from studies.harness.cli import OneLineParser, run_cli
from studies.training.policy_export import copy_training_logs
from studies.training.ppo_setup import TrainingSetup, load_setup, recipe
from studies.training.recipe_choice import MIN_SEEDS, Baseline, chosen_run, read_baseline, recipe_rows


def parser() -> OneLineParser:
    p = OneLineParser(prog="ppo_runs.py", description=__doc__.split("\n\n")[0])
    p.add_argument("runs", nargs="+", type=Path, help="training run folders (studies/train_ppo.py --out)")
    p.add_argument("--figure", type=Path, help="write the learning curves of every run here (PNG)")
    p.add_argument("--table", type=Path, help="write the table here (Markdown); it is printed either way")
    p.add_argument("--baseline", type=Path,
                   help="case-study folder of the PID on the held-out episodes: adds the recipe table")
    p.add_argument("--ship", type=Path, help="with --baseline: copy the chosen run's policy, card and logs here")
    p.add_argument("--prior", type=Path, metavar="CARD",
                   help="a shipped card (ppo_policy.json): the runs its recipe choice judged join the table as it "
                        "recorded them, for runs whose folders are not on this machine")
    return p


def prior_rows(card: Path) -> list[dict[str, Any]]:
    """The runs a shipped card's recipe choice recorded, as ``run_row`` rows (no folder: never shipped again)."""
    runs = json.loads(card.read_text()).get("training", {}).get("recipe_choice", {}).get("runs")
    if not runs:
        raise ValueError(f"--prior {card}: the card records no runs (studies/ppo_runs.py --ship writes them)")
    return [{"bar": 1.0, **r, "label": r["run"], "folder": None} for r in runs]


def ship(folder: Path, dest: Path, rows: list[dict[str, Any]], baseline: Baseline) -> None:
    """The chosen run's policy and card (with the recipe choice recorded), and its logs, into ``dest``."""
    card = json.loads((folder / "policy.json").read_text())
    card["training"]["recipe_choice"] = {
        "rule": "qualify: median held-out episodes kept over >= 3 seeds at least the PID's on the same episodes; "
                "ship the qualifying recipe with the lowest median mean |d - d*|, and its seed scoring best "
                "by the run's own rule (kept up to its selection bar, then mean |d - d*|)",
        "baseline": dataclasses.asdict(baseline), "recipes": recipe_rows(rows, baseline),
        "runs": [{k: r[k] for k in (*COLUMNS, "bar")} for r in rows]}
    copy_training_logs(folder, dest / "ppo_training")
    shutil.copyfile(folder / "policy.pt", dest / "ppo_policy.pt")
    write_text_atomic(dest / "ppo_policy.json", json.dumps(card, indent=2) + "\n")


def changes(setup: TrainingSetup, bar: float = 1.0) -> str:
    """What a run changed from its named recipe, as ``--set`` items, and its selection bar when it
    is not the earlier rule's (most kept first): the same training selected otherwise is another row;
    a perception other than projected and an ``--init`` start are named too."""
    sb3, training = recipe(setup.recipe, {})
    base = {"sb3": to_dict(sb3), "training": to_dict(training)}
    mine = {"sb3": to_dict(setup.sb3), "training": to_dict(setup.training)}
    diff = [f"{section}.{k}={v}" for section in ("sb3", "training") for k, v in mine[section].items()
            if base[section][k] != v]
    if setup.perception != "projected":
        diff.append(f"perception {setup.perception}")
    if setup.init:
        diff.append(f"init {Path(setup.init).parent.name}/{Path(setup.init).name}")
    if bar != 1.0:
        diff.append(f"selection bar {bar:g}")
    return ", ".join(diff) or "-"


def run_row(folder: Path) -> dict[str, Any]:
    setup = load_setup(folder)
    evals = read_rows(folder / "evaluations.csv")
    segments = json.loads((folder / "segments.json").read_text()) if (folder / "segments.json").exists() else []
    bar = run_bar(folder)
    best = selected(evals, bar)
    changed = changes(setup, bar)
    return {"run": folder.name, "recipe": setup.recipe, "changes": changed, "seed": setup.seed, "bar": bar,
            "steps": int(evals[-1]["timesteps"]) if evals else 0, "evaluations": len(evals),
            "wall_min": round(sum(s["wall_s"] for s in segments) / 60, 1),
            "selected_step": int(best["timesteps"]) if best else None,
            "kept": f"{int(best['kept'])}/{int(best['episodes'])}" if best else "-",
            "mean_abs_error": round(best["mean_abs_error"], 2) if best else None,
            "label": f"{setup.recipe} seed {setup.seed}" + ("" if changed == "-" else f" ({changed})"),
            "from_scratch_projected": setup.perception == "projected" and not setup.init,
            "folder": folder}


COLUMNS = ("run", "recipe", "changes", "seed", "steps", "wall_min", "evaluations", "selected_step", "kept",
           "mean_abs_error")


RECIPE_COLUMNS = ("recipe", "changes", "seeds", "median_kept", "median_mean_abs_error", "qualifies", "chosen")


def table(rows: list[dict[str, Any]], columns: tuple[str, ...] = COLUMNS) -> str:
    head = "| " + " | ".join(columns) + " |\n| " + " | ".join("---" for _ in columns) + " |\n"
    return head + "".join("| " + " | ".join(str(r[c]) for c in columns) + " |\n" for r in rows)


def recipe_table(rows: list[dict[str, Any]], baseline: Baseline) -> str:
    return (f"\nHeld-out bar: the {baseline.controller} keeps {baseline.kept}/{baseline.episodes} episodes "
            f"(mean |d - d*| {baseline.mean_abs_error:.2f} m); a recipe qualifies with a median kept at or above "
            f"it over at least {MIN_SEEDS} seeds, and the qualifying one closest to d* is chosen.\n\n"
            + table(recipe_rows(rows, baseline), RECIPE_COLUMNS))


def main() -> int:
    args = parser().parse_args()
    if args.ship and not args.baseline:
        raise ValueError("--ship needs --baseline: the recipe is chosen against the PID's held-out figures")
    fresh = [run_row(folder) for folder in args.runs]
    here = {r["run"] for r in fresh}
    rows = [*(r for r in (prior_rows(args.prior) if args.prior else []) if r["run"] not in here), *fresh]
    text = table(rows)
    baseline = read_baseline(args.baseline) if args.baseline else None
    if baseline:
        judged = [r["run"] for r in fresh if not r["from_scratch_projected"]]
        if judged:
            raise ValueError(f"--baseline: {judged[0]} is not a projected run from scratch, whose scores the PID's "
                             f"projected bar can judge: allowed such runs only (judge a fine-tune with "
                             f"studies/confirm_ppo.py --with-start)")
        text += recipe_table(rows, baseline)
    sys.stdout.write(text)
    if args.ship and baseline:
        run = chosen_run(rows, baseline)
        if run is None:
            raise ValueError("--ship: no recipe qualifies, so nothing is shipped")
        if run["folder"] is None:
            raise ValueError(f"--ship: the chosen run {run['run']} is a --prior row, whose folder is not here")
        ship(run["folder"], args.ship, rows, baseline)
        sys.stdout.write(f"shipped {run['run']} into {args.ship}\n")
    if args.table:
        write_text_atomic(args.table, text)
    if args.figure:
        learning_curves([(r["label"], r["folder"]) for r in rows if r["folder"] is not None], args.figure)
    return 0

if __name__ == "__main__":
    run_cli("ppo_runs.py", main)
