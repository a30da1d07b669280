"""Detection metrics: IoU, AP50 (all-point interpolated), precision and recall at a threshold."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from perception.box import BoundingBox, Detection
from perception.detector import DETECTION_THRESHOLD


def iou(a: BoundingBox, b: BoundingBox) -> float:
    iw = max(0.0, min(a.xmax, b.xmax) - max(a.xmin, b.xmin))
    ih = max(0.0, min(a.ymax, b.ymax) - max(a.ymin, b.ymin))
    inter = iw * ih
    union = a.area + b.area - inter
    return inter / union if union > 0 else 0.0


def average_precision(scores: np.ndarray, correct: np.ndarray, n_truth: int) -> float:
    """Area under the precision-recall curve with the precision envelope (VOC 2010+ / COCO style)."""
    if n_truth == 0:
        return float("nan")
    order = np.argsort(-scores, kind="stable")
    tp = np.cumsum(correct[order])
    fp = np.cumsum(~correct[order])
    recall = tp / n_truth
    precision = tp / np.maximum(tp + fp, 1)
    mrec = np.concatenate(([0.0], recall, [recall[-1] if len(recall) else 0.0]))
    mpre = np.concatenate(([1.0], precision, [0.0]))
    mpre = np.maximum.accumulate(mpre[::-1])[::-1]
    steps = np.nonzero(mrec[1:] != mrec[:-1])[0]
    return float(np.sum((mrec[steps + 1] - mrec[steps]) * mpre[steps + 1]))


@dataclass(frozen=True)
class DetectionReport:
    ap50: float
    precision: float
    recall: float
    false_positives_per_100_empty: float
    n_truth: int
    n_empty: int


def evaluate(detections: Sequence[Sequence[Detection]], truths: Sequence[BoundingBox | None],
             threshold: float = DETECTION_THRESHOLD, iou_threshold: float = 0.5,
             truth_mask: Sequence[bool] | None = None) -> DetectionReport:
    """Per-frame detections (any confidence) against one true box or None per frame.

    ``truth_mask`` selects the true boxes that count (e.g. 12 px and more); a detection matching an
    excluded box is neither a true nor a false positive. At most one detection per truth is correct.
    """
    scores, correct = [], []
    n_truth = 0
    tp_at = fp_at = n_empty = fp_empty = 0
    for i, (dets, truth) in enumerate(zip(detections, truths, strict=True)):
        counts = truth is not None and (truth_mask is None or truth_mask[i])
        n_truth += counts
        n_empty += truth is None
        matched = False
        for det in sorted(dets, key=lambda d: -d.confidence):
            hit = truth is not None and not matched and iou(det.box, truth) >= iou_threshold
            matched |= hit
            if truth is not None and not counts and hit:
                continue
            scores.append(det.confidence)
            correct.append(hit and counts)
            if det.confidence >= threshold:
                tp_at += hit and counts
                fp_at += not hit
                fp_empty += truth is None
    ap = average_precision(np.asarray(scores, dtype=np.float64), np.asarray(correct, dtype=bool), n_truth)
    precision = tp_at / max(tp_at + fp_at, 1)
    recall = tp_at / n_truth if n_truth else float("nan")
    fp100 = 100.0 * fp_empty / n_empty if n_empty else float("nan")
    return DetectionReport(ap, precision, recall, fp100, n_truth, n_empty)
