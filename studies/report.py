"""Regenerate the README's results tables and figures from the committed results, or check them.

    python studies/report.py            # rewrite every generated block of README.md, redraw the figures
    python studies/report.py --check    # exit 0 when README.md matches the results, 1 naming the first
                                        # block that differs

A generated block sits between ``<!-- report:NAME -->`` and ``<!-- /report:NAME -->``;
``studies/reporting/sections.py`` says which results each one is made from. ``--check`` does not draw:
figures depend on the matplotlib version, tables only on the results.
"""

from __future__ import annotations

import difflib
from pathlib import Path

from controllers.atomic_files import write_text_atomic
from studies.figures.case_figures import case_figures
from studies.harness.cli import OneLineParser, run_cli
from studies.harness.study_folder import load_study
from studies.reporting.readme_blocks import BlockError, block_text, replace_blocks
from studies.reporting.sections import SECTIONS, figure_studies
from studies.reporting.sources import study_summary

ROOT = Path(__file__).resolve().parents[1]


def parser() -> OneLineParser:
    p = OneLineParser(prog="report.py", description=__doc__.split("\n\n")[0])
    p.add_argument("--check", action="store_true", help="compare instead of writing; exit 1 at the first difference")
    p.add_argument("--readme", type=Path, default=ROOT / "README.md",
                   help="the file with the blocks (default: README.md)")
    p.add_argument("--root", type=Path, default=ROOT, help="where the results are (default: this repository)")
    p.add_argument("--no-figures", action="store_true", help="tables only")
    return p


def generate(root: Path, names: list[str]) -> dict[str, str]:
    return {name: SECTIONS[name](root) for name in names}


def check_names(found: list[str]) -> None:
    unknown = [n for n in found if n not in SECTIONS]
    if unknown:
        raise BlockError(f"README block {unknown[0]!r} has no generator: allowed {', '.join(SECTIONS)}")
    missing = [n for n in SECTIONS if n not in found]
    if missing:
        raise BlockError(f"the README has no block {missing[0]!r}: add <!-- report:{missing[0]} --> and its end")


def first_difference(name: str, old: str, new: str) -> str:
    diff = [d for d in difflib.unified_diff(old.splitlines(), new.splitlines(), lineterm="", n=0)
            if d[:1] in "+-" and not d.startswith(("+++", "---"))]
    return f"README block {name!r} differs from its results; first changed lines:\n  " + "\n  ".join(diff[:4])


def draw(root: Path) -> list[Path]:
    paths: list[Path] = []
    for folder in figure_studies(root):
        config, episodes = load_study(folder)
        study, scenario = config["study"], config["env"]["scenario"]
        summary = study_summary(folder)
        title = f"{study['distribution']}, {study['episodes']} episodes, {study['perception']} perception"
        paths += case_figures(episodes, study["controllers"], summary, title, folder,
                              scenario["desired_distance"], scenario["dt"]).values()
    return paths


def main() -> int:
    args = parser().parse_args()
    text = args.readme.read_text()
    current = block_text(text)
    check_names(list(current))
    fresh = generate(args.root, list(current))
    if args.check:
        for name, content in fresh.items():
            if current[name] != content:
                print(first_difference(name, current[name], content))
                return 1
        print(f"{args.readme.name}: {len(fresh)} generated blocks match the committed results")
        return 0
    updated = replace_blocks(text, fresh)
    changed = [n for n in fresh if current[n] != fresh[n]]
    if updated != text:
        write_text_atomic(args.readme, updated)
    print(f"{args.readme.name}: {len(changed)} of {len(fresh)} blocks rewritten" +
          (f" ({', '.join(changed)})" if changed else ""))
    if not args.no_figures:
        for path in draw(args.root):
            print(f"  drew {path}")
    return 0


if __name__ == "__main__":
    run_cli("report.py", main)
