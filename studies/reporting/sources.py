"""Reading the committed results a generated table is made from; a missing or stale one is named."""

from __future__ import annotations

import csv
from pathlib import Path
from typing import Any

from studies.harness.results_files import read_json_file


class SourceError(ValueError):
    """A result the README quotes is missing or in a format that predates what the table needs."""


def read_json(path: Path) -> Any:
    if not path.is_file():
        raise SourceError(f"{path} is missing")
    return read_json_file(path)  # a damaged file names itself and the position


def study_summary(folder: Path) -> dict[str, Any]:
    """A case study's ``summary.json`` with intervals and comparisons."""
    summary = read_json(folder / "summary.json")
    if not isinstance(summary, dict) or "comparisons" not in summary:
        raise SourceError(f"{folder}/summary.json has no intervals or comparisons: "
                          f"run python studies/summarize_study.py {folder}")
    return summary


def csv_rows(path: Path) -> list[dict[str, str]]:
    if not path.is_file():
        raise SourceError(f"{path} is missing")
    with path.open(newline="") as f:
        return list(csv.DictReader(f))
