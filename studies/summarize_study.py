"""Rewrite a study folder's summary.json and figures from its episodes.csv, or merge studies.

    python studies/summarize_study.py docs/results/full/nominal
    python studies/summarize_study.py runs/all --merge runs/cs/nominal --merge runs/ppo/nominal

The summary is a function of the episodes alone, so a folder written by an older release gains its
intervals and paired tests without flying a step. ``--merge`` joins studies flown on the same episodes
with different controllers (``studies.harness.study_folder``) into FOLDER, then summarizes it.
"""

from __future__ import annotations

from pathlib import Path

from studies.figures.case_figures import case_figures
from studies.harness.cli import OneLineParser, run_cli
from studies.harness.results import summarize, write_outputs
from studies.harness.study_folder import load_study, merge


def parser() -> OneLineParser:
    p = OneLineParser(prog="summarize_study.py", description=__doc__.split("\n\n")[0])
    p.add_argument("folder", type=Path, help="the study folder to (re)write")
    p.add_argument("--merge", type=Path, action="append", default=[],
                   help="a study folder flown on the same episodes; repeat for more. FOLDER's own study, "
                        "if it has one, comes first")
    p.add_argument("--no-plots", action="store_true", help="skip the figures")
    return p


def main() -> int:
    args = parser().parse_args()
    sources = ([args.folder] if (args.folder / "episodes.csv").exists() or not args.merge else []) + args.merge
    config, episodes = merge([(path, *load_study(path)) for path in sources])
    study = config["study"]
    summary = summarize(episodes, study["controllers"], int(study["seed"]))
    paths = write_outputs(args.folder, episodes, summary, config)
    if not args.no_plots:
        scenario = config["env"]["scenario"]
        title = f"{study['distribution']}, {study['episodes']} episodes, {study['perception']} perception"
        paths.update(case_figures(episodes, study["controllers"], summary, title, args.folder,
                                  scenario["desired_distance"], scenario["dt"]))
    print(f"{args.folder}: {len(episodes)} episodes of {', '.join(study['controllers'])}")
    for key, path in paths.items():
        print(f"  {key:<14} {path}")
    return 0


if __name__ == "__main__":
    run_cli("summarize_study.py", main)
