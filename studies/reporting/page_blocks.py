"""The generated blocks of several markdown files at once (README.md and the docs pages): which file
holds which block, and whether every known block is placed somewhere and every placed one is known."""

from __future__ import annotations

from collections.abc import Collection, Sequence
from pathlib import Path

from studies.reporting.readme_blocks import BlockError, block_text


def read_pages(paths: Sequence[Path]) -> dict[Path, tuple[str, dict[str, str]]]:
    """Each file's text and its blocks (name -> content); a malformed file is named in the error."""
    out = {}
    for path in paths:
        text = path.read_text()
        try:
            out[path] = (text, block_text(text))
        except BlockError as e:
            raise BlockError(f"{path}: {e}") from None
    return out


def check_coverage(pages: dict[Path, tuple[str, dict[str, str]]], known: Collection[str]) -> None:
    """Refuse a block no generator knows (naming its file) and a known block that no file holds."""
    for path, (_, blocks) in pages.items():
        unknown = [n for n in blocks if n not in known]
        if unknown:
            raise BlockError(f"{path}: block {unknown[0]!r} has no generator: allowed {', '.join(known)}")
    placed = {n for _, blocks in pages.values() for n in blocks}
    missing = [n for n in known if n not in placed]
    if missing:
        raise BlockError(f"no file holds the block {missing[0]!r} (of {len(missing)} unplaced): add "
                         f"<!-- report:{missing[0]} --> and its end to README.md or a docs page")
