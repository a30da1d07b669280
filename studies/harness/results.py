"""Study outputs: ``episodes.csv``, ``summary.json``, ``config.yaml``, optional per-step episode logs."""

from __future__ import annotations

import csv
import io
import json
import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from controllers.atomic_files import write_text_atomic
from controllers.typed_config import to_dict
from studies.harness.metrics import METRICS
from studies.harness.rollout import EpisodeResult

MANEUVER_COLUMNS = ("amplitude", "frequency", "plane")
CSV_COLUMNS = ("controller", "episode", "seed", *MANEUVER_COLUMNS, *METRICS, "termination", "failed", "error")


def _fmt(value: Any) -> str:
    if isinstance(value, float):
        return "nan" if math.isnan(value) else repr(round(value, 6))
    return str(value)


def episodes_csv(results: Sequence[EpisodeResult]) -> str:
    buf = io.StringIO()
    writer = csv.writer(buf, lineterminator="\n")
    writer.writerow(CSV_COLUMNS)
    for r in results:
        row = [r.controller, r.episode, r.seed, *(r.maneuver.get(k, "") for k in MANEUVER_COLUMNS),
               *(r.metrics[k] for k in METRICS), r.termination, int(r.failed), r.error]
        writer.writerow([_fmt(v) for v in row])
    return buf.getvalue()


def summarize(results: Sequence[EpisodeResult], controllers: Sequence[str]) -> dict[str, Any]:
    """Per controller: median, quartiles, mean of each metric over non-failed episodes; failures."""
    out: dict[str, Any] = {}
    for name in controllers:
        mine = [r for r in results if r.controller == name]
        ok = [r for r in mine if not r.failed]
        entry: dict[str, Any] = {"episodes": len(mine), "failed": len(mine) - len(ok),
                                 "terminations": {}, "metrics": {}}
        entry["failures"] = {}
        for r in mine:
            entry["terminations"][r.termination] = entry["terminations"].get(r.termination, 0) + 1
            if r.failed:
                reason = r.error.split(":")[0] or "unknown"
                entry["failures"][reason] = entry["failures"].get(reason, 0) + 1
        for metric in METRICS:
            vals = np.array([r.metrics[metric] for r in ok], dtype=np.float64)
            vals = vals[~np.isnan(vals)]
            if len(vals) == 0:
                entry["metrics"][metric] = None
                continue
            q1, med, q3 = np.percentile(vals, [25, 50, 75])
            entry["metrics"][metric] = {"median": float(med), "q1": float(q1), "q3": float(q3),
                                        "mean": float(vals.mean()), "n": len(vals)}
        out[name] = entry
    return out


def write_outputs(out: Path, results: Sequence[EpisodeResult], summary: dict[str, Any],
                  config: dict[str, Any]) -> dict[str, Path]:
    """Write the study folder; each file is written whole or not at all."""
    out.mkdir(parents=True, exist_ok=True)
    paths = {"episodes": out / "episodes.csv", "summary": out / "summary.json", "config": out / "config.yaml"}
    write_text_atomic(paths["config"], yaml.safe_dump(to_dict(config), sort_keys=False))
    write_text_atomic(paths["episodes"], episodes_csv(results))
    write_text_atomic(paths["summary"], json.dumps(summary, indent=2) + "\n")
    return paths


def summary_table(summary: dict[str, Any], metrics: Sequence[str]) -> str:
    """Markdown table: median [q1, q3] per controller and metric."""
    header = "| controller | " + " | ".join(metrics) + " | failed |"
    lines = [header, "|" + " --- |" * (len(metrics) + 2)]
    for name, entry in summary.items():
        cells = []
        for m in metrics:
            s = entry["metrics"].get(m)
            cells.append("n/a" if s is None else f"{s['median']:.4g} [{s['q1']:.4g}, {s['q3']:.4g}]")
        lines.append(f"| {name} | " + " | ".join(cells) + f" | {entry['failed']}/{entry['episodes']} |")
    return "\n".join(lines)
