"""Turn a PPO policy with its card (an SB3 ``.zip`` checkpoint, or an older card) into the shipped form.

    python studies/export_policy.py runs/ppo/checkpoints/ppo_950000_steps.zip my_policy.pt --card runs/ppo/policy.json

Writes ``DEST.pt`` (the network's tensors only, read back without unpickling) and ``DEST.json`` (the
card in the current format). The source's weights are read as tensors too: exporting a file runs none
of its code. ``train_ppo.py`` ships its selected checkpoint through the same function.
"""

from __future__ import annotations

import json
from pathlib import Path

from controllers.actions import ACTION_TABLE
from controllers.config import ConfigError, write_text_atomic
from controllers.policy_file import infer_network, read_state_dict, write_state_dict
from controllers.ppo import PolicyCard, load_card, load_policy, read_card
from studies.cli import OneLineParser, run_cli


def export_policy(source: Path, dest: Path, card: PolicyCard) -> Path:
    """``dest`` (``.pt``) and its card from the weights in ``source``, checked by loading them back."""
    if dest.suffix != ".pt":
        raise ConfigError(f"destination {dest} is invalid: allowed a name ending in .pt")
    state = read_state_dict(source)
    spec = infer_network(state, card.activation)
    load_policy(source, card)  # the weights fit the card's observation and the 13 actions
    exported = PolicyCard(card.observation, card.linear_fraction, card.yaw_fraction, card.training,
                          card.normalization, spec.activation, {"pi": list(spec.pi), "vf": list(spec.vf)})
    dest.parent.mkdir(parents=True, exist_ok=True)
    write_state_dict(state, dest)
    write_text_atomic(dest.with_suffix(".json"), json.dumps(exported.to_json(), indent=2) + "\n")
    return dest


def main() -> int:
    p = OneLineParser(prog="export_policy.py", description=__doc__.split("\n\n")[0])
    p.add_argument("source", type=Path, help="a .pt state dict or an SB3 .zip")
    p.add_argument("dest", type=Path, help="the exported policy, NAME.pt (its card goes to NAME.json)")
    p.add_argument("--card", type=Path, default=None,
                   help="the card to export with (default: the one beside SOURCE)")
    args = p.parse_args()
    card = read_card(args.card) if args.card else load_card(args.source)
    dest = export_policy(args.source, args.dest, card)
    print(f"wrote {dest} and {dest.with_suffix('.json')} ({len(ACTION_TABLE)} actions, "
          f"observation history {card.observation.history})")
    return 0


if __name__ == "__main__":
    run_cli("export_policy.py", main)
