"""MkDocs hook: the committed figures under results/ become part of the site.

The results pages live in docs/results/ and link figures as ``full/nominal/survival.png``; the figures
themselves stay in the repository's results/ folder, where the studies and the report tool write them.
This hook adds every PNG of results/ to MkDocs' files as ``results/<path>`` so those links resolve and
the figures are copied into the built site, without a copy under docs/.
"""

from __future__ import annotations

from pathlib import Path

from mkdocs.config.defaults import MkDocsConfig
from mkdocs.structure.files import File, Files

FIGURE_SUFFIXES = (".png",)


def results_folder(config: MkDocsConfig) -> Path:
    """The repository's results/ folder: beside mkdocs.yml."""
    return Path(config.config_file_path).resolve().parent / "results"


def on_files(files: Files, config: MkDocsConfig) -> Files:
    root = results_folder(config)
    if not root.is_dir():
        return files
    for path in sorted(root.rglob("*")):
        if path.suffix.lower() not in FIGURE_SUFFIXES or not path.is_file():
            continue
        relative = path.relative_to(root.parent).as_posix()  # results/full/nominal/survival.png
        if files.get_file_from_path(relative) is not None:
            raise ValueError(f"results figure {relative} collides with a file under docs/")
        files.append(File(relative, src_dir=str(root.parent), dest_dir=config.site_dir,
                          use_directory_urls=config.use_directory_urls))
    return files
