"""Regenerate the results tables and figures of README.md and the docs pages from the committed results, or check them.

    python studies/report.py            # rewrite every generated block of README.md and docs/**/*.md,
                                        # redraw the figures
    python studies/report.py --check    # exit 0 when every block matches the results, 1 naming the
                                        # file and block that differ

A generated block sits between ``<!-- report:NAME -->`` and ``<!-- /report:NAME -->``;
``studies/reporting/sections.py`` says which results each one is made from. Every block the tool
knows must appear in at least one of the files, and a file may not hold a block the tool does not
know. ``--check`` does not draw: figures depend on the matplotlib version, tables only on the results.
"""

from __future__ import annotations

from pathlib import Path

from studies.harness.cli import OneLineParser, run_cli

ROOT = Path(__file__).resolve().parents[1]


def parser() -> OneLineParser:
    p = OneLineParser(prog="report.py", description=__doc__.split("\n\n")[0])
    p.add_argument("--check", action="store_true",
                   help="compare instead of writing; exit 1 naming the first file and block that differ")
    p.add_argument("--pages", type=Path, default=ROOT,
                   help="the folder whose README.md and docs/**/*.md hold the blocks (default: this repository)")
    p.add_argument("--root", type=Path, default=ROOT, help="where results/ is (default: this repository)")
    p.add_argument("--no-figures", action="store_true", help="tables only")
    return p


def page_files(pages: Path) -> list[Path]:
    """README.md (when there is one) and every markdown page under docs/, in a stable order."""
    readme = [pages / "README.md"] if (pages / "README.md").is_file() else []
    return readme + sorted((pages / "docs").rglob("*.md"))


def first_difference(where: str, name: str, old: str, new: str) -> str:
    import difflib

    diff = [d for d in difflib.unified_diff(old.splitlines(), new.splitlines(), lineterm="", n=0)
            if d[:1] in "+-" and not d.startswith(("+++", "---"))]
    return f"{where}: block {name!r} differs from its results; first changed lines:\n  " + "\n  ".join(diff[:4])


def draw(root: Path) -> list[Path]:
    from studies.figures.case_figures import case_figures
    from studies.harness.study_folder import load_study
    from studies.reporting.sections import figure_studies
    from studies.reporting.sources import study_summary

    paths: list[Path] = []
    for folder in figure_studies(root):
        config, episodes = load_study(folder)
        study, scenario = config["study"], config["env"]["scenario"]
        summary = study_summary(folder)
        title = f"{study['distribution']}, {study['episodes']} episodes, {study['perception']} perception"
        paths += case_figures(episodes, study["controllers"], summary, title, folder,
                              scenario["desired_distance"], scenario["dt"]).values()
    return paths


def main(argv: list[str] | None = None) -> int:
    args = parser().parse_args(argv)
    from controllers.atomic_files import write_text_atomic
    from studies.reporting.page_blocks import check_coverage, read_pages
    from studies.reporting.readme_blocks import replace_blocks
    from studies.reporting.sections import sections

    pages = read_pages(page_files(args.pages))
    known = sections(args.root)
    check_coverage(pages, known)
    names = list(dict.fromkeys(n for blocks in pages.values() for n in blocks[1]))
    fresh = {name: known[name](args.root) for name in names}
    if args.check:
        for path, (_, current) in pages.items():
            for name, content in current.items():
                if content != fresh[name]:
                    print(first_difference(_shown(path, args.pages), name, content, fresh[name]))
                    return 1
        print(f"{len(pages)} files, {len(names)} generated blocks match the committed results")
        return 0
    for path, (text, current) in pages.items():
        changed = [n for n in current if current[n] != fresh[n]]
        if changed:
            write_text_atomic(path, replace_blocks(text, {n: fresh[n] for n in current}))
            print(f"{_shown(path, args.pages)}: {len(changed)} of {len(current)} blocks rewritten "
                  f"({', '.join(changed)})")
    print(f"{len(pages)} files, {len(names)} generated blocks")
    if not args.no_figures:
        for figure in draw(args.root):
            print(f"  drew {figure}")
    return 0


def _shown(path: Path, pages: Path) -> str:
    return str(path.relative_to(pages)) if path.is_relative_to(pages) else str(path)


if __name__ == "__main__":
    run_cli("report.py", main)
