"""Turn a PPO policy with its card (an SB3 ``.zip`` checkpoint, or an older card) into the shipped form.

    python studies/export_policy.py runs/ppo/checkpoints/ppo_950000_steps.zip my_policy.pt --card runs/ppo/policy.json

Writes ``DEST.pt`` (the network's tensors only, read back without unpickling) and ``DEST.json`` (the
card in the current format). Reading the source runs none of its code (``studies.training.policy_export``).
"""

from __future__ import annotations

from pathlib import Path

from controllers.actions import ACTION_TABLE
from controllers.ppo import load_card, read_card
from studies.harness.cli import OneLineParser, run_cli
from studies.training.policy_export import export_policy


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
