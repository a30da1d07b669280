"""Rewrite a study folder's summary.json and figures from its episodes.csv, or merge studies.

    python studies/summarize_study.py results/full/nominal
    python studies/summarize_study.py runs/all --merge runs/cs/nominal --merge runs/ppo/nominal
    python studies/summarize_study.py results/projected/nominal --drop ppo --merge runs/ppo_new/nominal

The summary is a function of the episodes alone, so a folder whose summary lacks the intervals and
paired tests gains them without flying a step. ``--merge`` joins studies flown on the same episodes
with different controllers (``studies.harness.study_folder``) into FOLDER, then summarizes it;
``--drop NAME`` first removes a controller from FOLDER's own study (one flown again, to replace it).
"""

from __future__ import annotations

from pathlib import Path

from controllers.typed_config import ConfigError
from studies.harness.cli import OneLineParser, run_cli


def parser() -> OneLineParser:
    p = OneLineParser(prog="summarize_study.py", description=__doc__.split("\n\n")[0])
    p.add_argument("folder", type=Path, help="the study folder to (re)write")
    p.add_argument("--merge", type=Path, action="append", default=[],
                   help="a study folder flown on the same episodes; repeat for more. FOLDER's own study, "
                        "if it has one, comes first")
    p.add_argument("--drop", action="append", default=[], metavar="NAME",
                   help="remove this controller from FOLDER's own study first (to replace it by a --merge)")
    p.add_argument("--no-plots", action="store_true", help="skip the figures")
    return p


def main(argv: list[str] | None = None) -> int:
    args = parser().parse_args(argv)
    from studies.harness.results import summarize, write_outputs
    from studies.harness.study_folder import drop, load_study, merge

    own = (args.folder / "episodes.csv").exists() or not args.merge
    if args.drop and not own:
        raise ConfigError(f"--drop: {args.folder} holds no study to drop controllers from")
    sources = [(path, *load_study(path)) for path in ([args.folder] if own else []) + args.merge]
    if args.drop:
        sources[0] = (sources[0][0], *drop(sources[0][1], sources[0][2], args.drop, args.folder))
    config, episodes = merge(sources)
    study = config["study"]
    summary = summarize(episodes, study["controllers"], int(study["seed"]))
    paths = write_outputs(args.folder, episodes, summary, config)
    if not args.no_plots:
        from studies.figures.case_figures import case_figures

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
