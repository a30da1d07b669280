"""Report blocks that an experiment file declares for itself, so no experiment's name or folders
live in the code: an ablation says which block shows it, what kind of table, and which studies.

    report:
      block: flowchart                  # the <!-- report:NAME --> block it fills
      table: ablation                   # paired kept-to-end of variant against default studies
      label: paper's flowchart
      baseline: default                 # the default's column name (optional)
      pairs:                            # distribution -> the two study folders, from the results root
        nominal: {variant: results/ablations/full_flowchart/nominal, default: results/full/nominal}

    report: {block: camera_motion_losses, table: loss_summary, source: results/ablations/.../why_lost.json}
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

from studies.reporting.case_tables import ablations_table
from studies.reporting.experiments import EXPERIMENTS, experiments
from studies.reporting.loss_tables import summary_table_from
from studies.reporting.sources import SourceError

TABLES = ("ablation", "loss_summary")


def _field(spec: dict[str, Any], key: str, where: str) -> Any:
    if key not in spec:
        raise SourceError(f"{where} has no report.{key}")
    return spec[key]


def _ablation(spec: dict[str, Any], where: str) -> Callable[[Path], str]:
    pairs = _field(spec, "pairs", where)
    label = str(_field(spec, "label", where))
    baseline = str(spec.get("baseline", "default"))
    if not isinstance(pairs, dict) or not pairs:
        raise SourceError(f"{where}: report.pairs must map distributions to {{variant, default}} study folders")
    for dist, pair in pairs.items():
        if not isinstance(pair, dict) or set(pair) != {"variant", "default"}:
            raise SourceError(f"{where}: report.pairs.{dist} must hold exactly variant and default")
    return lambda root: ablations_table(
        {d: (root / p["variant"], root / p["default"]) for d, p in pairs.items()}, label, baseline)


def _loss_summary(spec: dict[str, Any], where: str) -> Callable[[Path], str]:
    source = str(_field(spec, "source", where))
    return lambda root: summary_table_from(root / source)


def experiment_blocks(root: Path) -> dict[str, Callable[[Path], str]]:
    """Block name -> generator, for every experiment file with a ``report`` section."""
    blocks: dict[str, Callable[[Path], str]] = {}
    for doc in experiments(root):
        spec = doc.get("report")
        if spec is None:
            continue
        where = f"{root / EXPERIMENTS / doc['name']}.yaml"
        if not isinstance(spec, dict):
            raise SourceError(f"{where}: report must be a mapping with block and table")
        name, kind = str(_field(spec, "block", where)), _field(spec, "table", where)
        if name in blocks:
            raise SourceError(f"{where}: block {name!r} is already filled by another experiment")
        if kind == "ablation":
            blocks[name] = _ablation(spec, where)
        elif kind == "loss_summary":
            blocks[name] = _loss_summary(spec, where)
        else:
            raise SourceError(f"{where}: report.table={kind!r} is invalid: allowed {', '.join(TABLES)}")
    return blocks
