"""Judge one candidate policy against the shipped one on fresh held-out episodes, by the done-when's criterion.

    python studies/case_study.py --dist nominal --controllers pid --seed 10200 --episodes 100 \\
        --no-plots --quiet --out docs/results/ppo/reconfirm_ftdw12/pid
    python studies/case_study.py --dist nominal --controllers ppo --seed 10200 --episodes 100 \\
        --no-plots --quiet --out docs/results/ppo/reconfirm_ftdw12/shipped
    python studies/case_study.py --dist nominal --controllers ppo --seed 10200 --episodes 100 \\
        --set ppo.policy=docs/results/ppo/ftdw12/s1/policy.pt \\
        --no-plots --quiet --out docs/results/ppo/reconfirm_ftdw12/ftdw12_s1
    python studies/reconfirm_ppo.py --pid docs/results/ppo/reconfirm_ftdw12/pid \\
        --incumbent docs/results/ppo/reconfirm_ftdw12/shipped \\
        --candidate docs/results/ppo/reconfirm_ftdw12/ftdw12_s1 --policy docs/results/ppo/ftdw12/s1/policy.pt \\
        --ship controllers/data --run runs/ppo_ftdw12_s1

The rule is ``studies/training/reconfirmation.py``. Each study must have flown exactly the
episodes from seed 10200 (``--episodes``, default 100), nominal, with ``--perception`` (default
yolo_kcf, the full pipeline); the incumbent's with no ``--set`` (the shipped policy), the
candidate's with only ``--set ppo.policy=POLICY``. The verdict is printed (and written to
``--table``); the exit status is 0 either way. ``--ship DEST`` then replaces ``DEST/ppo_policy.pt``
with the candidate if, and only if, the rule says so (refused unless the incumbent's study flew that
very file);
the new card records the verdict (``reconfirmation``), the card it replaces (``replaces``), what the
candidate was fine-tuned from (``start``) and the recipe choice, and ``DEST/ppo_training`` gets the
logs of ``--run``, the training run whose checkpoint POLICY is.
"""

from __future__ import annotations

import dataclasses
import json
import sys
from pathlib import Path
from typing import Any

from controllers.atomic_files import write_text_atomic
from controllers.policy_file import same_tensors
from controllers.ppo import PolicyCard
from controllers.typed_config import ConfigError
from sim.frontends import FRONT_ENDS
from studies.harness.cli import OneLineParser, run_cli
from studies.harness.content_hash import sha256_file
from studies.harness.study_folder import study_flew
from studies.training.policy_export import copy_training_logs, export_policy
from studies.training.ppo_setup import checkpoint_path, load_setup, start_card
from studies.training.recipe_choice import study_rows
from studies.training.reconfirmation import (
    ALPHA,
    MAX_MEDIAN_DISTANCE_M,
    RECONFIRMATION_EPISODES,
    RECONFIRMATION_SEED,
    Flown,
    Verdict,
    reconfirmation_seeds,
    reconfirmed,
    verdict_table,
)


def parser() -> OneLineParser:
    p = OneLineParser(prog="reconfirm_ppo.py", description=__doc__.split("\n\n")[0])
    p.add_argument("--pid", type=Path, required=True, help="case study of the PID on the fresh episodes")
    p.add_argument("--incumbent", type=Path, required=True, help="case study of the shipped policy (no --set)")
    p.add_argument("--candidate", type=Path, required=True, help="case study of the candidate policy")
    p.add_argument("--policy", type=str, required=True, help="the candidate's policy.pt, as passed to --set")
    p.add_argument("--episodes", type=int, default=RECONFIRMATION_EPISODES,
                   help=f"episodes from seed {RECONFIRMATION_SEED} (default: {RECONFIRMATION_EPISODES})")
    p.add_argument("--perception", choices=list(FRONT_ENDS), default="yolo_kcf",
                   help="the perception the studies flew (default: yolo_kcf)")
    p.add_argument("--table", type=Path, help="write the verdict here (Markdown); it is printed either way")
    p.add_argument("--ship", type=Path, help="replace ppo_policy.pt and its card in this folder if the candidate "
                                             "replaces it by the rule")
    p.add_argument("--run", type=Path, help="with --ship: the training run (train_ppo.py --out) whose checkpoint "
                                            "the candidate is")
    return p


def _summary(f: Flown) -> dict[str, Any]:
    return {"name": f.name, "kept": f.kept_count, "episodes": len(f.seeds), "median_distance": f.median_distance}


def ship(dest: Path, policy: Path, run: Path, flown: dict[str, Flown], studies: dict[str, Path],
         verdict: Verdict, perception: str) -> Path:
    """The candidate as ``dest/ppo_policy.pt`` with its card, if the rule replaces the shipped policy
    with it and the ``incumbent`` study flew the file in ``dest`` (refused otherwise, before writing)."""
    shipped = dest / "ppo_policy.pt"
    if not verdict.replaces:
        raise ConfigError(f"--ship: {policy} does not replace the shipped policy by the rule: allowed only a "
                          f"candidate whose three tests hold; nothing shipped")
    if not study_flew(studies["incumbent"], shipped):
        raise ConfigError(f"--ship: {studies['incumbent']} did not fly {shipped} as it is now: allowed only over "
                          f"the policy the candidate was judged against")
    if not study_flew(studies["candidate"], policy):
        raise ConfigError(f"--ship: {studies['candidate']} did not fly {policy} as it is now")
    card = json.loads(policy.with_suffix(".json").read_text())
    training: dict[str, Any] = card["training"]
    step = int(training["selection"]["selected"]["timesteps"])
    if not same_tensors(checkpoint_path(run, step), policy):
        raise ConfigError(f"--run {run}: its checkpoint at {step} steps is not {policy}: allowed only the run "
                          f"the candidate was selected from")
    before = json.loads((dest / "ppo_policy.json").read_text())["training"]
    training["reconfirmation"] = {
        "rule": f"on {len(flown['pid'].seeds)} fresh nominal episodes, more kept than the shipped policy by an "
                f"exact McNemar test at p < {ALPHA}, at least as many as the PID, median average distance "
                f"<= {MAX_MEDIAN_DISTANCE_M:g} m",
        "run": run.name, "perception": perception, "seeds": [flown["pid"].seeds[0], flown["pid"].seeds[-1]],
        "studies": {k: str(v) for k, v in studies.items()},
        **{k: _summary(f) for k, f in flown.items()}, "verdict": dataclasses.asdict(verdict)}
    training["recipe_choice"] = before.get("recipe_choice")
    training["replaces"] = {"policy": str(shipped), "sha256": sha256_file(shipped),
                            **{k: v for k, v in before.items() if k != "recipe_choice"}}
    setup = load_setup(run)
    begun = start_card(setup)  # what the candidate was fine-tuned from (None for a run from scratch)
    if begun is not None:
        training["start"] = {"policy": setup.init, "sha256": setup.init_sha256, **begun.training}
    export_policy(policy, shipped, PolicyCard.from_json(card, str(policy.with_suffix(".json"))))
    copy_training_logs(run, dest / "ppo_training")
    return shipped


def main() -> int:
    args = parser().parse_args()
    if args.episodes < 1:
        raise ConfigError(f"--episodes {args.episodes} is invalid: allowed >= 1")
    if args.ship is not None and args.run is None:
        raise ConfigError("--ship needs --run: the training run whose checkpoint the candidate is")
    seeds = reconfirmation_seeds(args.episodes)
    pid = Flown.from_rows("pid", study_rows(args.pid, "pid", seeds, None, args.perception))
    incumbent = Flown.from_rows("shipped", study_rows(args.incumbent, "ppo", seeds, None, args.perception))
    candidate = Flown.from_rows(args.policy, study_rows(args.candidate, "ppo", seeds,
                                                         {"ppo": {"policy": args.policy}}, args.perception))
    verdict = reconfirmed(pid, incumbent, candidate)
    text = verdict_table(pid, incumbent, candidate, verdict)
    sys.stdout.write(text)
    if args.table:
        write_text_atomic(args.table, text)
    if args.ship is not None and not verdict.replaces:
        sys.stdout.write("nothing shipped: the shipped policy stays\n")
    elif args.ship is not None:
        studies = {"pid": args.pid, "incumbent": args.incumbent, "candidate": args.candidate}
        flown = {"pid": pid, "incumbent": incumbent, "candidate": candidate}
        path = ship(args.ship, Path(args.policy), args.run, flown, studies, verdict, args.perception)
        sys.stdout.write(f"shipped {args.policy}: {path}\n")
    return 0


if __name__ == "__main__":
    run_cli("reconfirm_ppo.py", main)
