"""A PPO policy in the shipped form: the network's tensors (``.pt``) and its card in the current format.

The source (a ``.pt`` or an SB3 ``.zip`` checkpoint) is read as tensors too, so exporting a file runs
none of its code; ``train_ppo.py`` ships its selected checkpoint this way. ``export_policy`` is the one
writer of model cards: each card records the sha256 of the ``.pt`` written beside it
(``weights_sha256``), which every load of the policy checks.
"""

from __future__ import annotations

import json
import shutil
from pathlib import Path

from controllers.atomic_files import write_text_atomic
from controllers.policy_file import infer_network, read_state_dict, write_state_dict
from controllers.ppo import PolicyCard, load_policy
from controllers.typed_config import ConfigError
from perception.weights_file import sha256_file


def export_policy(source: Path, dest: Path, card: PolicyCard) -> Path:
    """``dest`` (``.pt``) and its card from the weights in ``source``, checked by loading them back.

    ``card`` describes ``source`` (a sha256 on it is checked against ``source``); the card written
    beside ``dest`` is the same with the network's shape and ``dest``'s own sha256."""
    if dest.suffix != ".pt":
        raise ConfigError(f"destination {dest} is invalid: allowed a name ending in .pt")
    state = read_state_dict(source)
    spec = infer_network(state, card.activation)
    load_policy(source, card)  # the weights fit the card's observation and the 13 actions
    dest.parent.mkdir(parents=True, exist_ok=True)
    write_state_dict(state, dest)
    exported = PolicyCard(card.observation, card.linear_fraction, card.yaw_fraction, card.training,
                          card.normalization, spec.activation, {"pi": list(spec.pi), "vf": list(spec.vf)},
                          sha256_file(dest))
    write_text_atomic(dest.with_suffix(".json"), json.dumps(exported.to_json(), indent=2) + "\n")
    load_policy(dest, exported)  # what was written reads back under its card
    return dest


def copy_training_logs(run: Path, logs: Path) -> Path:
    """A run's training logs (episodes, evaluations, segments, setup, SB3 progress) into ``logs``,
    replacing what was there: the shipped policy's logs are the run's it came from."""
    logs.mkdir(parents=True, exist_ok=True)
    for old in logs.iterdir():
        old.unlink()
    for name in ("episodes.csv", "evaluations.csv", "segments.json", "setup.yaml"):
        shutil.copyfile(run / name, logs / name)
    for progress in sorted(run.glob("progress_*/progress.csv")):
        shutil.copyfile(progress, logs / f"{progress.parent.name}.csv")
    return logs
