"""Confirm the PPO to ship: the best checkpoints of each seed, flown on 100 fresh held-out episodes.

    python studies/case_study.py --dist nominal --controllers pid --perception projected \\
        --seed 10100 --episodes 100 --no-plots --out docs/results/ppo/confirm_pid
    python studies/confirm_ppo.py runs/ppo_dw6bar_s0 runs/ppo_dw6bar_s1 runs/ppo_dw6bar_s2 \\
        --baseline docs/results/ppo/confirm_pid --out docs/results/ppo/confirm \\
        --table docs/ppo_confirmation.md --ship controllers/data

The rule is ``studies/training/ppo_confirmation.py``. Each candidate is exported from its
checkpoint (tensors only) to ``OUT/<run>_<step>/policy.pt`` with its card, then flown by
``case_study.py`` into ``OUT/<run>_<step>/nominal`` (a finished study is read, not flown again;
an interrupted one resumes). The runs are the chosen recipe's seeds (``ppo_runs.py`` chooses the
recipe); ``--ship`` replaces the shipped policy with the confirmed checkpoint and adds the
confirmation to its card, keeping the card's recipe choice.

The candidates fly the runs' own perception (all runs must share it; the baseline must have flown it
too), so a fine-tune on the full pipeline is confirmed on the full pipeline; ``--perception`` flies
another one, e.g. the full pipeline for runs trained on projected perception. ``--with-start`` adds
the step-0 checkpoint of runs begun from ``--init`` (the policy they started from), flown once per
start file, so a fine-tune ships only if it beats what it started from (``docs/ppo_finetune.md``):

    python studies/confirm_ppo.py runs/ppo_ft_s0 runs/ppo_ft_s1 runs/ppo_ft_s2 --top 1 --with-start \
        --baseline docs/results/ppo/confirm_pid_full --out docs/results/ppo/confirm_ft \
        --table docs/ppo_finetune_confirmation.md

``--incumbent`` does the same for runs that did not begin from the shipped policy: it flies that policy
on its own card, once, into ``OUT/shipped_start``, so a recipe trained from scratch ships only if it
beats the policy it would replace on the same episodes (``docs/ppo_scratch_turns.md``).
"""

from __future__ import annotations

import dataclasses
import json
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from controllers.atomic_files import write_text_atomic
from controllers.policy_file import same_tensors
from controllers.ppo import PolicyCard, read_card
from controllers.typed_config import ConfigError
from sim.frontends import FRONT_ENDS
from studies.figures.learning_curves import read_rows, run_bar
from studies.harness.cli import OneLineParser, run_cli
from studies.harness.content_hash import sha256_file
from studies.reporting.formats import table as markdown_table
from studies.training.policy_export import copy_training_logs, export_policy
from studies.training.ppo_confirmation import (
    CONFIRMATION_EPISODES,
    CONFIRMATION_SEED,
    CONFIRMATION_TOP,
    Candidate,
    candidate_name,
    confirmation_seeds,
    confirmed,
    top_checkpoints,
)
from studies.training.ppo_setup import (
    TrainingSetup,
    checkpoint_normalization,
    checkpoint_path,
    load_setup,
    start_card,
)
from studies.training.recipe_choice import Baseline, read_baseline

ROOT = Path(__file__).resolve().parents[1]


def parser() -> OneLineParser:
    p = OneLineParser(prog="confirm_ppo.py", description=__doc__.split("\n\n")[0])
    p.add_argument("runs", nargs="+", type=Path, help="the chosen recipe's training run folders")
    p.add_argument("--baseline", type=Path, required=True,
                   help=f"case study of the PID on the confirmation episodes (--seed {CONFIRMATION_SEED} "
                        f"--episodes {CONFIRMATION_EPISODES} --perception projected)")
    p.add_argument("--out", type=Path, required=True, help="folder for the candidates' policies and studies")
    p.add_argument("--top", type=int, default=CONFIRMATION_TOP,
                   help=f"checkpoints per run, best by its selection (default: {CONFIRMATION_TOP})")
    p.add_argument("--with-start", action="store_true",
                   help="also fly step 0 of runs begun from --init (their start, once per start file)")
    p.add_argument("--incumbent", type=Path,
                   help="also fly this policy (the shipped ppo_policy.pt) on its own card, once: the runs "
                        "ship only if they beat it (not for fine-tunes of it: use --with-start)")
    p.add_argument("--perception", choices=list(FRONT_ENDS),
                   help="fly the confirmation with this perception (default: the one the runs trained on)")
    p.add_argument("--workers", type=int, default=0, help="case-study workers (default: 0 = one per core)")
    p.add_argument("--table", type=Path, help="write the table here (Markdown); it is printed either way")
    p.add_argument("--ship", type=Path, help="replace ppo_policy.pt and its card in this folder with the confirmed one")
    return p


def candidate_card(folder: Path, timesteps: int) -> PolicyCard:
    """The card of ``folder``'s checkpoint at ``timesteps``: the run's setup and that checkpoint's statistics."""
    setup = load_setup(folder)
    training = {"candidate_of": folder.name, "timesteps": timesteps, "seed": setup.seed}
    return setup.card(training, checkpoint_normalization(checkpoint_path(folder, timesteps)))


def _fly(policy: Path, study: Path, workers: int, perception: str) -> None:
    command = [sys.executable, str(ROOT / "studies" / "case_study.py"), "--dist", "nominal", "--controllers", "ppo",
               "--perception", perception, "--seed", str(CONFIRMATION_SEED), "--episodes", str(CONFIRMATION_EPISODES),
               "--workers", str(workers), "--no-plots", "--quiet", "--set", f"ppo.policy={policy}", "--out", str(study)]
    if subprocess.run(command).returncode != 0:
        raise ValueError(f"the confirmation study of {policy} failed (its error is above); a folder {study} "
                         "left by another policy or setting must be removed first")


def run_perception(runs: list[Path]) -> str:
    """The one perception all ``runs`` trained and selected on (the confirmation flies it)."""
    found = {folder: load_setup(folder).perception for folder in runs}
    if len(set(found.values())) != 1:
        raise ConfigError(f"the runs trained on different perceptions ({found}): allowed runs of one perception")
    return next(iter(found.values()))


def candidate_rows(folder: Path, top: int, with_start: bool, starts: set[str]) -> list[dict[str, float]]:
    """``folder``'s best ``top`` evaluation rows, and with ``with_start`` its step 0 when the run began
    from an ``--init`` file not yet in ``starts`` (which it joins); a run whose start is already in
    ``starts`` offers no step 0, since those are the same tensors."""
    setup = load_setup(folder)
    rows = read_rows(folder / "evaluations.csv")
    chosen = top_checkpoints(rows, run_bar(folder), top)
    if not (with_start and setup.init):
        return chosen
    if setup.init_sha256 in starts:  # its step 0 is the start another run already offers
        return [r for r in chosen if int(r["timesteps"]) != 0]
    starts.add(setup.init_sha256)
    return chosen + [r for r in rows if int(r["timesteps"]) == 0 and r not in chosen]


@dataclass(frozen=True)
class Flight:
    """One candidate to export and fly: its evaluation row, weights, destination and card."""

    row: dict[str, float]
    source: Path
    policy: Path
    card: PolicyCard
    start: bool


def flight_plan(folder: Path, out: Path, top: int, with_start: bool, starts: set[str]) -> list[Flight]:
    """``folder``'s candidates (``candidate_rows``). A run that flies another action table than its
    start (``training.yaw_fraction``) offers its step 0 as its own candidate, on its own table, and
    the start is flown apart, on the start's own card, once per start file (``OUT/<run>_start``,
    ``Flight.start``); on the start's table, step 0 is the start, as before (``OUT/<run>_0``)."""
    setup = load_setup(folder)
    start = start_card(setup)
    own_table = _same_table(start, setup)
    plan = [Flight(row, checkpoint_path(folder, int(row["timesteps"])),
                   out / candidate_name({"run": folder.name, "timesteps": int(row["timesteps"])}) / "policy.pt",
                   candidate_card(folder, int(row["timesteps"])), False)
            for row in candidate_rows(folder, top, with_start and own_table, starts)]
    if with_start and start is not None and not own_table and setup.init_sha256 not in starts:
        starts.add(setup.init_sha256)
        selected = start.training.get("selection", {}).get("selected", UNSCORED)  # not by these runs' table
        plan.append(Flight(selected, ROOT / setup.init,
                           out / candidate_name({"run": folder.name, "start": True}) / "policy.pt", start, True))
    return plan


INCUMBENT = "shipped"  # the run name of the policy that ``--incumbent`` flies
UNSCORED = {"timesteps": 0, "kept": 0, "episodes": 0, "mean_abs_error": 0.0}  # a row the runs' selection never scored


def incumbent_flight(policy: Path, out: Path, runs: list[Path]) -> Flight:
    """The policy that ``runs`` would replace, as a candidate on its own card, flown apart from them
    (``OUT/shipped_start``) and winning ties; refused beside a fine-tune of that policy, whose start is
    ``--with-start``'s (a run begun from another policy, or from scratch, is judged against it)."""
    begun = [f.name for f in runs if (init := load_setup(f).init) and same_tensors(ROOT / init, policy)]
    if begun:
        raise ConfigError(f"--incumbent {policy}: {begun} began from its weights: allowed only runs begun "
                          "elsewhere (a fine-tune's start is --with-start)")
    card = read_card(policy.with_suffix(".json"))
    return Flight(card.training.get("selection", {}).get("selected", UNSCORED), policy,
                  out / candidate_name({"run": INCUMBENT, "start": True}) / "policy.pt", card, True)


def on_starts_table(setup: TrainingSetup) -> bool:
    """Whether a run flies its start's action table (a fresh run, or a start without a card, does)."""
    return _same_table(start_card(setup), setup)


def is_start(chosen: Candidate, runs: list[Path]) -> bool:
    """Whether the confirmed candidate is the policy the fine-tune began from: flown apart, or the
    step 0 of a run on the start's own table (the same tensors and the same actions)."""
    if chosen.start:
        return True
    setup = load_setup(next(f for f in runs if f.name == chosen.run))
    return chosen.timesteps == 0 and bool(setup.init) and on_starts_table(setup)


def candidates(folder: Path, out: Path, top: int, workers: int, with_start: bool = False,
               starts: set[str] | None = None, perception: str | None = None) -> list[Candidate]:
    """``folder``'s candidates (``flight_plan``), each exported and flown on the confirmation episodes
    with ``perception`` (default: the run's own)."""
    setup = load_setup(folder)
    return [flown(f, folder.name, setup.seed, workers, perception or setup.perception)
            for f in flight_plan(folder, out, top, with_start, starts if starts is not None else set())]


def flown(f: Flight, run: str, seed: int, workers: int, perception: str) -> Candidate:
    """``f`` exported and flown on the confirmation episodes (a finished study is read, not flown again)."""
    if not f.policy.exists():
        export_policy(f.source, f.policy, f.card)
    study = f.policy.parent / "nominal"
    config = {"ppo": {"policy": str(f.policy)}}
    try:
        score = read_baseline(study, "ppo", confirmation_seeds(), config, perception)
    except (FileNotFoundError, ValueError):
        _fly(f.policy, study, workers, perception)
        score = read_baseline(study, "ppo", confirmation_seeds(), config, perception)
    return Candidate(run, seed, 0 if f.start else int(f.row["timesteps"]), int(f.row["kept"]),
                     int(f.row["episodes"]), float(f.row["mean_abs_error"]), score.kept, score.episodes,
                     score.mean_abs_error, f.start)


def _same_table(start: PolicyCard | None, setup: TrainingSetup) -> bool:
    run = setup.card({}, None)
    return start is None or (start.linear_fraction, start.yaw_fraction) == (run.linear_fraction, run.yaw_fraction)


COLUMNS = ("run", "seed", "step", "selection kept", "selection mean |d - d*| (m)", "confirmation kept",
           "confirmation mean |d - d*| (m)", "ships")


def table(found: list[Candidate], chosen: Candidate, baseline: Baseline, perception: str = "projected") -> str:
    rows = [[c.run, str(c.seed), "0 (start)" if c.start else str(c.timesteps),
             f"{c.selection_kept}/{c.selection_episodes}" if c.selection_episodes else "-",
             f"{c.selection_error:.2f}" if c.selection_episodes else "-", f"{c.kept}/{c.episodes}",
             f"{c.mean_abs_error:.2f}",
             "**yes**" if c == chosen else "no"] for c in found]
    note = (f"\nThe bar: the {baseline.controller} keeps {baseline.kept}/{baseline.episodes} of the confirmation "
            f"episodes (seeds {CONFIRMATION_SEED}-{CONFIRMATION_SEED + baseline.episodes - 1}, {perception} "
            f"perception; mean |d - d*| "
            f"{baseline.mean_abs_error:.2f} m). Kept counts up to the bar, then the lowest mean |d - d*| ships.\n")
    return markdown_table(list(COLUMNS), rows) + note


def ship(dest: Path, found: list[Candidate], chosen: Candidate, baseline: Baseline, runs: list[Path],
         top: int, perception: str | None = None, incumbent: Path | None = None) -> Path:
    """The confirmed checkpoint as ``dest/ppo_policy.pt``; its card is its run's, with the stage-1 row of
    that checkpoint as the selection, the confirmation added and the shipped card's recipe choice kept.
    A fresh run confirmed against the ``incumbent`` keeps the card it replaces under ``replaces``."""
    folder = next(f for f in runs if f.name == chosen.run)
    setup = load_setup(folder)
    shipped = json.loads((dest / "ppo_policy.json").read_text())
    choice = shipped["training"].get("recipe_choice")
    if incumbent is not None:
        _check_start(incumbent, dest / "ppo_policy.pt", "the runs were confirmed against")
    elif setup.init:
        _check_start(Path(setup.init), dest / "ppo_policy.pt", "the fine-tune started from")
    elif not choice or chosen.run not in {r["run"] for r in choice["runs"]}:
        raise ValueError(f"--ship: {dest / 'ppo_policy.json'} records no recipe choice that judged {chosen.run} "
                         f"(ship the recipe with studies/ppo_runs.py --ship first)")
    card = json.loads((folder / "policy.json").read_text())
    training: dict[str, Any] = card["training"]
    row = next(r for r in read_rows(folder / "evaluations.csv") if int(r["timesteps"]) == chosen.timesteps)
    training["selection"]["selected"] = {k: (int(v) if k in ("timesteps", "kept", "episodes") else v)
                                         for k, v in row.items()}
    training["confirmation"] = {
        "rule": f"the {top} best checkpoints of each seed by its selection, flown on "
                f"{baseline.episodes} nominal episodes from seed {CONFIRMATION_SEED}; kept up to the PID's "
                f"fraction there, then lowest mean |d - d*|; ties: earliest step, lowest seed",
        "baseline": dataclasses.asdict(baseline),
        "candidates": [dataclasses.asdict(c) for c in found],
        "chosen": {"run": chosen.run, "timesteps": chosen.timesteps}, "perception": perception or setup.perception,
        "with_start": bool(setup.init), "incumbent": str(incumbent) if incumbent is not None else None}
    training["recipe_choice"] = choice
    replaced = {k: v for k, v in shipped["training"].items() if k != "recipe_choice"}
    if incumbent is not None:  # what the run replaces, beaten on the same episodes, and what it grew from
        training["replaces"] = {"policy": str(incumbent), "sha256": sha256_file(incumbent), **replaced}
        begun = start_card(setup)  # None for a fresh run
        if begun is not None:
            training["start"] = {"policy": setup.init, "sha256": setup.init_sha256, **begun.training}
    elif setup.init:  # what the fine-tune started from: the card it replaces (its own start too), less the choice
        training["start"] = {"policy": setup.init, "sha256": setup.init_sha256, **replaced}
    export_policy(checkpoint_path(folder, chosen.timesteps), dest / "ppo_policy.pt",
                  PolicyCard.from_json(card, str(folder / "policy.json")))
    copy_training_logs(folder, dest / "ppo_training")
    return dest / "ppo_policy.pt"


def _check_start(start: Path, shipped: Path, what: str) -> None:
    """A fine-tune ships only over the policy it started from, other runs only over the policy they were
    confirmed against (the same tensors)."""
    if not same_tensors(start, shipped):
        raise ValueError(f"--ship: {what} {start}, which is not the shipped {shipped}: "
                         f"allowed only over the policy the candidates were judged against")


def main() -> int:
    args = parser().parse_args()
    trained = run_perception(args.runs)  # the runs must share one, whichever the confirmation flies
    perception = args.perception or trained
    baseline = read_baseline(args.baseline, "pid", confirmation_seeds(), perception=perception)
    incumbent = incumbent_flight(args.incumbent, args.out, args.runs) if args.incumbent is not None else None
    if incumbent is not None and args.ship:  # refused before any flight, not after an hour of them
        _check_start(incumbent.source, args.ship / "ppo_policy.pt", "the runs are confirmed against")
    starts: set[str] = set()
    found = [c for folder in args.runs
             for c in candidates(folder, args.out, args.top, args.workers, args.with_start, starts, perception)]
    if incumbent is not None:
        found.append(flown(incumbent, INCUMBENT, 0, args.workers, perception))
    chosen = confirmed(found, baseline.kept / baseline.episodes)
    text = table(found, chosen, baseline, perception)
    sys.stdout.write(text)
    if args.table:
        write_text_atomic(args.table, text)
    if args.ship and is_start(chosen, args.runs):
        who = "the incumbent" if incumbent is not None else "the start"
        sys.stdout.write(f"{who} is confirmed: the shipped policy stays\n")
    elif args.ship:
        path = ship(args.ship, found, chosen, baseline, args.runs, args.top, perception, args.incumbent)
        sys.stdout.write(f"shipped {chosen.run} at {chosen.timesteps} steps: {path}\n")
    return 0


if __name__ == "__main__":
    run_cli("confirm_ppo.py", main)
