"""Evaluate detector weights on held-out rendered sets: AP50, false positives, recall vs size.

    chasebench evaluate-detector --eval data/detector/eval --empty data/detector/empty

Apparent size is the geometric mean of the true box's sides, sqrt(w h), in pixels (the target
at the desired 8 m is about 17 x 9 px: size 12.4). Reported: AP50 over all targets and over
targets of 12 px and more; precision and recall at the 0.75 confidence threshold; false positives
per 100 target-free frames at 0.75 (the frames without the target in the evaluation sequences plus
the dedicated target-free set); recall at 0.75 by size bin, plotted. Writes detector_eval.json,
detector_eval.md and recall_vs_size.png into --out.
"""

from __future__ import annotations

import itertools
import json
import os
from pathlib import Path

os.environ.setdefault("OMP_NUM_THREADS", "1")

import numpy as np
from tqdm import tqdm

from controllers.atomic_files import write_text_atomic
from perception.detector import DETECTION_THRESHOLD
from perception.evaluation import evaluate, iou
from studies.harness.cli import OneLineParser, run_cli
from studies.training.detector_data import add_labelled_set_args, load_rgb, read_labels

SIZE_BINS = (0, 4, 6, 8, 10, 12, 16, 24, 48, 1000)
THRESHOLD = DETECTION_THRESHOLD


def parser() -> OneLineParser:
    p = OneLineParser(prog="evaluate_detector.py", description=__doc__.split("\n\n")[0])
    add_labelled_set_args(p, "--eval", "data/detector/eval", "runs/detector_eval")
    return p


def main(argv: list[str] | None = None) -> int:
    args = parser().parse_args(argv)
    from perception.yolo import DEFAULT_WEIGHTS, YoloDetector
    from studies.training.dataset_cache import DEFAULT_SETS, ensure_set

    args.weights = args.weights or DEFAULT_WEIGHTS
    det = YoloDetector(args.weights, threads=1)  # bad weights fail before any set is rendered
    for folder in (args.eval, args.empty):
        if folder in DEFAULT_SETS:
            ensure_set(folder)
    labels = read_labels(args.eval)
    empty = read_labels(args.empty) if args.empty else []
    dets = [det.detect(load_rgb(lab.image)) for lab in tqdm(labels, desc="eval frames", unit="frame")]
    empty_dets = [det.detect(load_rgb(lab.image)) for lab in tqdm(empty, desc="empty frames", unit="frame")]
    truths = [lab.box for lab in labels]
    overall = evaluate(dets, truths, THRESHOLD)
    big = evaluate(dets, truths, THRESHOLD, truth_mask=[b is not None and b.size >= 12 for b in truths])
    free = evaluate(dets + empty_dets, truths + [lab.box for lab in empty], THRESHOLD)
    bins = []
    for lo, hi in itertools.pairwise(SIZE_BINS):
        hits = [any(d.confidence >= THRESHOLD and iou(d.box, b) >= 0.5 for d in ds)
                for ds, b in zip(dets, truths, strict=True) if b is not None and lo <= b.size < hi]
        bins.append({"size_px": [lo, hi], "n": len(hits), "recall": float(np.mean(hits)) if hits else None})
    result = {
        "weights": _shown(args.weights), "meta": {k: det.meta.get(k) for k in ("command", "seed", "best_epoch")},
        "ap50": overall.ap50, "ap50_12px_and_more": big.ap50, "precision_at_0.75": overall.precision,
        "recall_at_0.75": overall.recall, "recall_at_0.75_12px_and_more": big.recall,
        "false_positives_per_100_target_free_frames": free.false_positives_per_100_empty,
        "target_free_frames": free.n_empty, "targets": overall.n_truth, "targets_12px_and_more": big.n_truth,
        "recall_by_size": bins,
    }
    args.out.mkdir(parents=True, exist_ok=True)
    write_text_atomic(args.out / "detector_eval.json", json.dumps(result, indent=2) + "\n")
    md = markdown(result)
    write_text_atomic(args.out / "detector_eval.md", md + "\n")
    plot(bins, args.out / "recall_vs_size.png")
    print(md)
    print(f"\nwrote {args.out}/detector_eval.json, detector_eval.md, recall_vs_size.png")
    return 0


def _shown(path: Path) -> str:
    """The weights as a path relative to the working directory when under it, so a committed result
    does not carry the machine's folder names."""
    try:
        return str(path.resolve().relative_to(Path.cwd().resolve()))
    except ValueError:
        return str(path)


def markdown(r: dict) -> str:
    lines = [
        "| metric | value |", "| --- | --- |",
        f"| AP50, all targets ({r['targets']}) | {r['ap50']:.3f} |",
        f"| AP50, targets of 12 px and more ({r['targets_12px_and_more']}) | {r['ap50_12px_and_more']:.3f} |",
        f"| precision / recall at 0.75 | {r['precision_at_0.75']:.3f} / {r['recall_at_0.75']:.3f} |",
        f"| recall at 0.75, 12 px and more | {r['recall_at_0.75_12px_and_more']:.3f} |",
        f"| false positives per 100 target-free frames ({r['target_free_frames']}) | "
        f"{r['false_positives_per_100_target_free_frames']:.2f} |",
    ]
    return "\n".join(lines)


def plot(bins: list[dict], path: Path) -> None:
    from studies.figures import pyplot as plt

    centers = [np.sqrt(max(b["size_px"][0], 1) * min(b["size_px"][1], 64)) for b in bins if b["recall"] is not None]
    recall = [b["recall"] for b in bins if b["recall"] is not None]
    fig, ax = plt.subplots(figsize=(5, 3.2))
    ax.plot(centers, recall, "o-")
    ax.axvline(12, color="0.5", linestyle="--", linewidth=1)
    ax.set_xscale("log")
    ax.set_xlabel("apparent size sqrt(w h) (px)")
    ax.set_ylabel("recall at confidence 0.75, IoU 0.5")
    ax.set_ylim(0, 1.02)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=150)
    plt.close(fig)


if __name__ == "__main__":
    run_cli("evaluate_detector.py", main)
