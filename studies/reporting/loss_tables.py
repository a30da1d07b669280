"""The tables of ``chasebench why-lost``: per group of logs, how many were lost and why; per episode, the
target's steps in view and perception's misses."""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

from studies.harness.loss_cause import FAR_PX, KEPT, LEFT_VIEW, MISSED
from studies.reporting.formats import num, table

EPISODE_HEADER = ["episode log", "controller", "seed", "steps", "ended", "steps in view", "in view, no box",
                  "longest run in view, no box", "box, out of view", "last step in view",
                  "in view in the final loss window", "why"]
SUMMARY_HEADER = ["logs", "episodes", "kept", "lost: left the view", "lost: missed in view",
                  "steps in view without a box", "longest run of them", "box centre error in view, RMS",
                  f"boxes over {FAR_PX:.0f} px off"]


def episode_table(rows: list[dict[str, Any]]) -> str:
    return table(EPISODE_HEADER, [[r["label"], r["controller"], str(r["seed"]), str(r["steps"]), r["termination"],
                                   str(r["in_view"]), str(r["missed"]), str(r["longest_miss"]), str(r["carried"]),
                                   str(r["last_in_view"]),
                                   str(r["visible_at_loss"]) if r["termination"] == "lost" else "-", r["cause"]]
                                  for r in rows])


def summary_table(rows: list[dict[str, Any]]) -> str:
    """One row per label, in the order the labels first appear."""
    out = []
    for label in dict.fromkeys(r["label"] for r in rows):
        mine = [r for r in rows if r["label"] == label]
        in_view, missed = sum(r["in_view"] for r in mine), sum(r["missed"] for r in mine)
        share = f" ({num(100 * missed / in_view, 2)} %)" if in_view else ""
        causes = [str(sum(r["cause"] == c for r in mine)) for c in (KEPT, LEFT_VIEW, MISSED)]
        boxed, far = sum(r["boxed_in_view"] for r in mine), sum(r["far_boxes"] for r in mine)
        rms = f"{num(math.sqrt(sum(r['box_error_sq'] for r in mine) / boxed))} px" if boxed else "n/a"
        far_share = f"{far} ({num(100 * far / boxed, 2)} %)" if boxed else "0"
        out.append([label, str(len(mine)), *causes, f"{missed} of {in_view}{share}",
                    str(max(r["longest_miss"] for r in mine)), rms, far_share])
    return table(SUMMARY_HEADER, out)


def loss_tables(rows: list[dict[str, Any]]) -> str:
    return summary_table(rows) + "\n" + episode_table(rows)


def summary_table_from(path: Path) -> str:
    """The committed ``why_lost.json`` as its summary."""
    return summary_table(json.loads(path.read_text()))
