"""Comparing study outputs: everything but the wall-time columns, which no result may depend on."""

import csv
import io
from pathlib import Path

from studies.harness.metrics import TIMING_METRICS


def csv_without_timing(path: Path) -> str:
    rows = list(csv.DictReader(path.read_text().splitlines()))
    for r in rows:
        for k in TIMING_METRICS:
            r.pop(k)
    buf = io.StringIO()
    if rows:
        w = csv.DictWriter(buf, fieldnames=list(rows[0]), lineterminator="\n")
        w.writeheader()
        w.writerows(rows)
    return buf.getvalue()
