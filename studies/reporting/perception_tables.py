"""The detector's and the perception study's tables, from their committed outputs."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from studies.harness.intervals import mean_ci, wilson
from studies.reporting.formats import num, table
from studies.reporting.sources import csv_rows, read_json

TRACKERS = ("yolo", "kcf", "yolo_kcf_paper", "yolo_kcf", "yolo_kcf_ego")


def detector_table(path: Path) -> str:
    """AP50, recall with its Wilson interval (targets as trials), false positives on target-free frames."""
    r = read_json(path)
    n, n12 = r["targets"], r["targets_12px_and_more"]
    rec, rec12 = wilson(round(r["recall_at_0.75"] * n), n), wilson(round(r["recall_at_0.75_12px_and_more"] * n12), n12)
    fp_frames = r["target_free_frames"]
    fp = round(r["false_positives_per_100_target_free_frames"] * fp_frames / 100)
    rows = [
        [f"AP50, targets of 12 px and more ({n12})", f"{r['ap50_12px_and_more']:.3f}", ">= 0.95"],
        [f"AP50, all targets ({n}, down to 2 px)", f"{r['ap50']:.3f}", ""],
        ["recall at confidence 0.75, 12 px and more (95 % CI)",
         f"{r['recall_at_0.75_12px_and_more']:.3f} ({rec12[0]:.3f}-{rec12[1]:.3f})", ""],
        ["precision / recall at 0.75, all targets", f"{r['precision_at_0.75']:.3f} / {r['recall_at_0.75']:.3f} "
         f"(recall {rec[0]:.3f}-{rec[1]:.3f})", ""],
        [f"false positives per 100 target-free frames at 0.75 ({fp_frames} frames)",
         f"{r['false_positives_per_100_target_free_frames']:.2f} ({fp} boxes)", "<= 1"],
    ]
    return table(["metric", "value", "target"], rows)


def perception_table(folder: Path, seed: int = 0) -> str:
    """Per tracker over the evaluation sequences: FPS, RMSE against the truth (mean over sequences with
    a bootstrap interval over sequences: frames within a sequence are not independent), and rates."""
    rows = csv_rows(folder / "per_sequence.csv")
    summary = read_json(folder / "summary.json")["trackers"]
    out = []
    present = [t for t in TRACKERS if t in summary]
    for i, name in enumerate(present):
        mine = [r for r in rows if r["tracker"] == name]
        fps = np.array([float(r["fps"]) for r in mine])
        rmse = np.array([float(r["rmse_truth_px"]) for r in mine])
        rmse = rmse[~np.isnan(rmse)]
        low, high = mean_ci(rmse, [seed, i])
        vs_yolo = summary[name]["rmse_vs_yolo_px"]
        out.append([name, f"{num(fps.min())} / {num(fps.max())} / {num(fps.mean())}",
                    f"{rmse.mean():.2f} ({low:.2f}-{high:.2f})",
                    "-" if name == "yolo" else f"{vs_yolo['mean']:.2f}",
                    f"{summary[name]['yolo_call_rate']['mean']:.3f}", f"{summary[name]['lost_frames_pct']:.1f} %",
                    f"{summary[name]['false_boxes_pct']:.1f} %"])
    speedups = "; ".join(f"{t} {summary[f'speedup_{t}_over_yolo']:.2f}x" for t in present if t.startswith("yolo_kcf"))
    note = (f"\n{len(rows) // len(present)} sequences. Frames per second over YOLO alone's, in total "
            f"perception time: {speedups}.\n")
    return table(["tracker", "FPS min / max / mean", "RMSE vs truth px, mean (95 % CI)", "RMSE vs YOLO px, mean",
                  "YOLO calls per frame", "frames lost", "false boxes"], out) + note
