"""Why episodes were lost: for each episode log, whether the target left the view or perception missed it.

    python studies/episode.py --controller mpc --dist high_amp --seed 23 --out runs/ep23
    chasebench why-lost runs/ep23/episode.npz other/episode.npz --label default --label previous
    chasebench why-lost runs/study_a/episodes/*.npz runs/study_b/episodes/*.npz

Reads episode logs (``studies/episode.py`` writes one per replay; a study keeps them with
``--save-episodes``), prints a summary per label (episodes kept, lost with the target out of view, lost with it in
view) and one row per log, and with ``--out`` writes them as ``why_lost.md`` and ``why_lost.json``
there. Labels name the logs in order (default: the log's folder, or the study's for a log a study
kept in its ``episodes/``).
"""

from __future__ import annotations

import json
from pathlib import Path

from controllers.atomic_files import write_text_atomic
from studies.harness import episode_log
from studies.harness.cli import OneLineParser, output_folder, run_cli


def parser() -> OneLineParser:
    p = OneLineParser(prog="why_lost.py", description=__doc__.split("\n\n")[0])
    p.add_argument("logs", nargs="+", type=Path, help="episode logs (.npz)")
    p.add_argument("--label", action="append", default=[], help="a name per log, in order (repeatable)")
    p.add_argument("--out", type=Path, default=None, help="folder for why_lost.md and why_lost.json")
    return p


def default_label(log: Path) -> str:
    """The folder a log is in, or the study's folder for a log a study kept (``<study>/episodes/``)."""
    folder = log.resolve().parent
    return folder.parent.name if folder.name == "episodes" else folder.name


def main(argv: list[str] | None = None) -> int:
    args = parser().parse_args(argv)
    from studies.harness.loss_cause import account
    from studies.reporting.loss_tables import loss_tables

    if args.label and len(args.label) != len(args.logs):
        raise ValueError(f"--label was given {len(args.label)} times for {len(args.logs)} logs: "
                         "allowed none or one per log")
    out = output_folder(args.out) if args.out else None
    labels = args.label or [default_label(p) for p in args.logs]
    rows = [{"label": label, "log": str(path), **account(episode_log.load(path)).as_dict()}
            for label, path in zip(labels, args.logs, strict=True)]
    text = loss_tables(rows)
    print(text, end="")
    if out is not None:
        out.mkdir(parents=True, exist_ok=True)
        write_text_atomic(out / "why_lost.json", json.dumps(rows, indent=2) + "\n")
        write_text_atomic(out / "why_lost.md", text)
    return 0


if __name__ == "__main__":
    run_cli("why_lost.py", main)
