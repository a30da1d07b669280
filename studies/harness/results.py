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
from controllers.registry import REFERENCE
from controllers.typed_config import read_text_file, to_dict
from studies.harness.feasibility import feasible_seeds, kept_of_feasible
from studies.harness.intervals import median_ci, proportion
from studies.harness.metrics import METRICS
from studies.harness.paired_tests import compare
from studies.harness.results_files import ResultsFileError
from studies.harness.rollout import EpisodeResult
from studies.harness.survival import kept_to_end

MANEUVER_COLUMNS = ("amplitude", "frequency", "plane")
CSV_COLUMNS = ("controller", "episode", "seed", *MANEUVER_COLUMNS, *METRICS, "termination", "failed", "error")
_TAIL = ("termination", "failed", "error")


def metric_columns(results: Sequence[EpisodeResult]) -> tuple[str, ...]:
    """The built-in metrics, then the user metrics the results hold, in the order first met."""
    extra: dict[str, None] = {}
    for r in results:
        extra |= {k: None for k in r.metrics if k not in METRICS}
    return (*METRICS, *extra)


def _fmt(value: Any) -> str:
    if isinstance(value, float):
        return "nan" if math.isnan(value) else repr(round(value, 6))
    return str(value)


def episodes_csv(results: Sequence[EpisodeResult]) -> str:
    buf = io.StringIO()
    writer = csv.writer(buf, lineterminator="\n")
    metrics = metric_columns(results)
    writer.writerow(("controller", "episode", "seed", *MANEUVER_COLUMNS, *metrics, *_TAIL))
    for r in results:
        row = [r.controller, r.episode, r.seed, *(r.maneuver.get(k, "") for k in MANEUVER_COLUMNS),
               *(r.metrics.get(k, math.nan) for k in metrics), r.termination, int(r.failed), r.error]
        writer.writerow([_fmt(v) for v in row])
    return buf.getvalue()


def read_episodes(path: Path) -> list[EpisodeResult]:
    """The rows of an ``episodes.csv`` (no per-episode stats or trajectories: the CSV does not keep them).
    A row cut short, or a cell that is not what its column holds, is a ``ResultsFileError`` naming the
    file, the line and the column."""
    text = read_text_file(path, "episodes file", ResultsFileError)
    reader = csv.DictReader(io.StringIO(text, newline=""))
    try:
        header = reader.fieldnames or []
        missing = [c for c in CSV_COLUMNS if c not in header]
        if missing:
            raise ResultsFileError(f"{path} is not an episodes.csv: its header lacks {', '.join(missing)}")
        metrics = (*METRICS, *header[header.index(METRICS[-1]) + 1:header.index(_TAIL[0])])
        out = []
        for row in reader:
            out.append(_episode(row, path, reader.line_num, len(header), metrics))
    except csv.Error as exc:
        raise ResultsFileError(f"{path} line {reader.line_num} is not valid CSV ({exc})") from None
    if not out:
        raise ResultsFileError(f"{path} holds no episodes (a header only: the file is cut short)")
    return out


def _episode(row: dict[str | Any, str | Any], path: Path, line: int, width: int,
             metrics: Sequence[str] = METRICS) -> EpisodeResult:
    """One ``episodes.csv`` row; ``line`` (its line in the file) and the column name any error."""
    if None in row or any(v is None for v in row.values()):  # too many cells, or too few
        cells = width + len(row.get(None) or []) if None in row else sum(v is not None for v in row.values())
        raise ResultsFileError(f"{path} line {line} has {cells} cells, the header {width}: the row is cut short "
                               f"or damaged")

    def number(column: str, kind: type = float, blank: float | None = None) -> Any:
        cell = row[column].strip()
        if not cell and blank is not None:
            return blank
        try:
            return kind(cell)
        except ValueError:
            wanted = "an integer" if kind is int else "a number"
            raise ResultsFileError(f"{path} line {line}, column {column}: {row[column]!r} is not {wanted}") from None

    if row["failed"] not in ("0", "1"):
        raise ResultsFileError(f"{path} line {line}, column failed: {row['failed']!r} is not 0 or 1")
    # an episode whose process died has no known maneuver: its cells are empty
    maneuver = {"amplitude": number("amplitude", blank=math.nan), "frequency": number("frequency", blank=math.nan),
                "plane": row["plane"]}
    return EpisodeResult(row["controller"], number("episode", int), number("seed", int), maneuver,
                         {k: number(k) for k in metrics}, row["termination"], failed=row["failed"] == "1",
                         error=row["error"])


def summarize(results: Sequence[EpisodeResult], controllers: Sequence[str], seed: int = 0) -> dict[str, Any]:
    """``controllers``: per controller, each metric's median with a bootstrap 95 % interval (seeded by
    ``seed``), quartiles and mean over non-failed episodes, the episodes kept to the end with a Wilson
    interval, and failures. ``comparisons``: every pair of contenders on the same seeds
    (``paired_tests.compare``), the privileged reference apart.
    With the privileged reference flown, ``feasible`` lists the seeds it kept and each controller has
    ``kept_of_feasible`` (``studies.harness.feasibility``)."""
    out: dict[str, Any] = {}
    feasible = feasible_seeds(results) if REFERENCE in controllers else None
    for index, name in enumerate(controllers):
        mine = [r for r in results if r.controller == name]
        ok = [r for r in mine if not r.failed]
        entry: dict[str, Any] = {"episodes": len(mine), "failed": len(mine) - len(ok),
                                 "terminations": {}, "metrics": {}}
        entry["failures"] = {}
        if mine:
            entry["kept_to_end"] = proportion(sum(kept_to_end(r) for r in mine), len(mine))
        if feasible is not None:
            entry["kept_of_feasible"] = kept_of_feasible(results, name, feasible)
        for r in mine:
            entry["terminations"][r.termination] = entry["terminations"].get(r.termination, 0) + 1
            if r.failed:
                reason = r.error.split(":")[0] or "unknown"
                entry["failures"][reason] = entry["failures"].get(reason, 0) + 1
        for m, metric in enumerate(metric_columns(results)):
            vals = np.array([r.metrics.get(metric, math.nan) for r in ok], dtype=np.float64)
            vals = vals[~np.isnan(vals)]
            if len(vals) == 0:
                entry["metrics"][metric] = None
                continue
            q1, med, q3 = np.percentile(vals, [25, 50, 75])
            entry["metrics"][metric] = {"median": float(med), "median_ci": list(median_ci(vals, [seed, index, m])),
                                        "q1": float(q1), "q3": float(q3), "mean": float(vals.mean()), "n": len(vals)}
        out[name] = entry
    contenders = [c for c in controllers if c != REFERENCE]  # the reference is no contender: not in the Holm family
    summary: dict[str, Any] = {"controllers": out, "comparisons": compare(results, contenders)}
    if feasible is not None:
        summary["feasible"] = {"reference": REFERENCE, "seeds": feasible}
    return summary


def write_outputs(out: Path, results: Sequence[EpisodeResult], summary: dict[str, Any],
                  config: dict[str, Any]) -> dict[str, Path]:
    """Write the study folder; each file is written whole or not at all."""
    out.mkdir(parents=True, exist_ok=True)
    paths = {"episodes": out / "episodes.csv", "summary": out / "summary.json", "config": out / "config.yaml"}
    write_text_atomic(paths["config"], yaml.safe_dump(to_dict(config), sort_keys=False))
    write_text_atomic(paths["episodes"], episodes_csv(results))
    write_text_atomic(paths["summary"], json.dumps(summary, indent=2) + "\n")
    return paths


def kept_cell(entry: dict[str, Any], key: str = "kept_to_end") -> str:
    """``14/25 (0.37-0.73)``: the count kept to the end (or ``key``: kept of feasible) and its Wilson
    95 % interval."""
    k = entry.get(key)
    if k is None:
        return "n/a"
    low, high = k["ci95"]
    return f"{k['count']}/{k['episodes']} ({low:.2f}-{high:.2f})"


def summary_table(summary: dict[str, Any], metrics: Sequence[str]) -> str:
    """Markdown table: median [q1, q3] per controller and metric, then kept to the end and failures."""
    feasible = "feasible" in summary
    header = "| controller | " + " | ".join(metrics) + " | kept to end (95 % CI) |"
    header += " kept of feasible (95 % CI) | failed |" if feasible else " failed |"
    lines = [header, "|" + " --- |" * (len(metrics) + 3 + feasible)]
    for name, entry in summary["controllers"].items():
        cells = []
        for m in metrics:
            s = entry["metrics"].get(m)
            cells.append("n/a" if s is None else f"{s['median']:.4g} [{s['q1']:.4g}, {s['q3']:.4g}]")
        failed = f"{entry['failed']}/{entry['episodes']}"
        of_feasible = f" {kept_cell(entry, 'kept_of_feasible')} |" if feasible else ""
        label = f"{name} (reference)" if name == REFERENCE else name
        lines.append(f"| {label} | " + " | ".join(cells) + f" | {kept_cell(entry)} |{of_feasible} {failed} |")
    return "\n".join(lines)


def comparisons_table(summary: dict[str, Any]) -> str:
    """Markdown table of the paired tests: the difference b - a and its Holm-corrected p-value."""
    lines = ["| a | b | pairs | length: median b - a (rank-biserial r), p | avg distance (m): median b - a (r), p "
             "| kept: only a / only b, p | log-rank p |", "|" + " --- |" * 7]
    for c in summary["comparisons"]:
        if "length" not in c:
            lines.append(f"| {c['a']} | {c['b']} | 0 | n/a | n/a | n/a | n/a |")
            continue
        ln, dist, kept = c["length"], c["avg_distance"], c["kept_to_end"]
        lines.append(f"| {c['a']} | {c['b']} | {c['episodes']} | {_signed_rank(ln, '.4g')} "
                     f"| {_signed_rank(dist, '.3g')} | {kept['a_only']} / {kept['b_only']}, {_p(kept)} "
                     f"| {_p(c['survival'])} |")
    return "\n".join(lines)


def _signed_rank(test: dict[str, Any], fmt: str) -> str:
    return f"{test['median_difference']:+{fmt}} (r {test['rank_biserial']:+.2f}), {_p(test)}"


def _p(test: dict[str, Any]) -> str:
    p = test["p_holm"]
    return "<0.001" if p < 0.001 else f"{p:.3f}"
