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
        --candidate docs/results/ppo/reconfirm_ftdw12/ftdw12_s1 --policy docs/results/ppo/ftdw12/s1/policy.pt

The rule is ``studies/training/reconfirmation.py``. Each study must have flown exactly the
episodes from seed 10200 (``--episodes``, default 100), nominal, with ``--perception`` (default
yolo_kcf, the full pipeline); the incumbent's with no ``--set`` (the shipped policy), the
candidate's with only ``--set ppo.policy=POLICY``. The verdict is printed (and written to
``--table``); the exit status is 0 either way.
"""

from __future__ import annotations

import sys
from pathlib import Path

from controllers.atomic_files import write_text_atomic
from controllers.typed_config import ConfigError
from sim.frontends import FRONT_ENDS
from studies.harness.cli import OneLineParser, run_cli
from studies.training.recipe_choice import study_rows
from studies.training.reconfirmation import (
    RECONFIRMATION_EPISODES,
    RECONFIRMATION_SEED,
    Flown,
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
    return p


def main() -> int:
    args = parser().parse_args()
    if args.episodes < 1:
        raise ConfigError(f"--episodes {args.episodes} is invalid: allowed >= 1")
    seeds = reconfirmation_seeds(args.episodes)
    pid = Flown.from_rows("pid", study_rows(args.pid, "pid", seeds, None, args.perception))
    incumbent = Flown.from_rows("shipped", study_rows(args.incumbent, "ppo", seeds, None, args.perception))
    candidate = Flown.from_rows(args.policy, study_rows(args.candidate, "ppo", seeds,
                                                         {"ppo": {"policy": args.policy}}, args.perception))
    text = verdict_table(pid, incumbent, candidate, reconfirmed(pid, incumbent, candidate))
    sys.stdout.write(text)
    if args.table:
        write_text_atomic(args.table, text)
    return 0


if __name__ == "__main__":
    run_cli("reconfirm_ppo.py", main)
