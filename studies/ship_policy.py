"""Ship the policy an experiment chose: its checkpoint's tensors and a model card, written to the shipped path.

    python studies/ship_policy.py my_recipe                    # to controllers.ppo.SHIPPED_POLICY
    python studies/ship_policy.py my_recipe --dest /tmp/p.pt   # anywhere else (a trial, a test)

The one way a policy ships. ``studies/evaluate_ppo.py`` records the experiment's choice (a run and a
step) in ``result.evaluation.chosen``, the run relative to ``--root`` (where its experiment file is);
this reads that checkpoint as tensors only (a ``.pt`` state dict or an SB3 ``.zip``'s ``policy.pth``,
never unpickled), checks it against the run's checkpoint ledger, and writes a ``.pt`` and its
``.json`` card through the one card writer (``studies.training.policy_export``). The card records
the experiment it came from. Shipped to the default path, the experiment file records
``result.shipped_policy`` and no other file keeps one.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from studies.harness.cli import OneLineParser, run_cli

ROOT = Path(__file__).resolve().parents[1]
TENSOR_FILES = (".pt", ".zip")  # a state dict, or an SB3 checkpoint read for its tensors alone


def parser() -> OneLineParser:
    p = OneLineParser(prog="ship_policy.py", description=__doc__.split("\n\n")[0])
    p.add_argument("experiment", help="an experiment's name (results/experiments/NAME.yaml) or its file's path")
    p.add_argument("--dest", type=Path, help="where the .pt goes, its card beside it "
                                             "(default: controllers.ppo.SHIPPED_POLICY)")
    p.add_argument("--root", type=Path, default=ROOT, help="where results/experiments is (default: this repository)")
    return p


def chosen_checkpoint(doc: dict[str, Any], where: Path, root: Path) -> tuple[Path, int]:
    """The run folder and step ``evaluate_ppo.py`` chose, as the experiment file under ``root``
    records them (``read_experiment`` has checked their types); the run resolved against ``root``."""
    from controllers.typed_config import ConfigError
    from studies.training.checkpoint_evaluation import recorded_run

    choice = (doc["result"].get("evaluation") or {}).get("chosen")
    if choice is None:
        raise ConfigError(f"{where} records no chosen checkpoint: run studies/evaluate_ppo.py on it first")
    return recorded_run(choice["run"], root), int(choice["step"])


def shipped_card_training(doc: dict[str, Any], run: Path, step: int) -> dict[str, Any]:
    """The card's training record: the run's own record (its command, setup, versions) with the
    experiment's evaluation in place of the run's selection."""
    import json

    from controllers.typed_config import read_text_file

    card = run / "policy.json"
    training = json.loads(read_text_file(card, "the run's model card")).get("training", {}) if card.is_file() else {}
    return {**training, "experiment": doc["name"], "run": run.name, "step": step,
            "selection": doc["result"]["evaluation"]}


def main(argv: list[str] | None = None) -> int:
    args = parser().parse_args(argv)
    from controllers.ppo import SHIPPED_POLICY
    from controllers.typed_config import ConfigError
    from studies.harness.content_hash import CheckpointLedger
    from studies.reporting.experiments import experiments, read_experiment, resolve, write_experiment
    from studies.training.policy_export import export_policy
    from studies.training.ppo_setup import checkpoint_normalization, checkpoint_path, load_setup

    path = resolve(args.experiment, args.root)
    doc = read_experiment(path)
    run, step = chosen_checkpoint(doc, path, args.root)
    source = checkpoint_path(run, step)
    if source.suffix not in TENSOR_FILES or not source.is_file():
        raise ConfigError(f"checkpoint {source} is invalid: allowed an existing {' or '.join(TENSOR_FILES)} file "
                          "of tensors")
    CheckpointLedger(source.parent).verify(source, source.with_suffix(".json"))
    dest = args.dest if args.dest is not None else SHIPPED_POLICY
    setup = load_setup(run)
    card = setup.card(shipped_card_training(doc, run, step), checkpoint_normalization(source))
    export_policy(source, dest, card)
    print(f"shipped {run.name} at step {step} ({doc['name']}) to {dest} and {dest.with_suffix('.json').name}")
    if dest.resolve() == SHIPPED_POLICY.resolve():
        for other in experiments(args.root):
            if other["name"] != doc["name"] and "shipped_policy" in other["result"]:
                other["result"].pop("shipped_policy")
                write_experiment(resolve(other["name"], args.root), other)
        doc["result"]["shipped_policy"] = {"seed": setup.seed, "step": step, "run": run.name,
                                           "path": "controllers.ppo.SHIPPED_POLICY"}
        write_experiment(path, doc)
    return 0


if __name__ == "__main__":
    run_cli("ship_policy.py", main)
