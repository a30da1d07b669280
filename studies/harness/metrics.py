"""Per-episode metrics from the logged steps."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

METRICS = (
    "length", "avg_distance", "mean_range_error", "in_view_fraction", "detection_rate",
    "mean_centering_error_px", "control_effort", "perception_age_s", "frames_dropped", "act_median_ms",
    "act_p95_ms",
)
TIMING_METRICS = ("act_median_ms", "act_p95_ms")


@dataclass
class StepLog:
    """The control steps' columns the metrics read (``studies.harness.step_record`` records them)."""

    distance: list[float]
    in_view: list[bool]
    detected: list[bool]
    centering_px: list[float]  # true box centre to image centre; NaN when not in view
    effort: list[float]  # squared command in units of the limits, summed over axes
    act_ms: list[float]
    age: list[float]  # age of the perception result the controller acted on (s): 0 without latency
    frames: tuple[int, int] = (0, 0)  # frames processed and dropped by the compute model


def episode_metrics(log: StepLog, desired_distance: float) -> dict[str, float]:
    n = len(log.distance)
    if n == 0:
        return {k: (0.0 if k == "length" else math.nan) for k in METRICS}
    d = np.asarray(log.distance)
    centering = np.asarray(log.centering_px)
    seen = centering[~np.isnan(centering)]
    act = np.asarray(log.act_ms) if log.act_ms else np.array([math.nan])
    return {
        "length": float(n),
        "avg_distance": float(d.mean()),
        "mean_range_error": float(np.abs(d - desired_distance).mean()),
        "in_view_fraction": float(np.mean(log.in_view)),
        "detection_rate": float(np.mean(log.detected)),
        "mean_centering_error_px": float(seen.mean()) if len(seen) else math.nan,
        "control_effort": float(np.mean(log.effort)),
        "perception_age_s": float(np.mean(log.age)) if log.age else 0.0,
        "frames_dropped": float(log.frames[1] / max(1, sum(log.frames))),
        "act_median_ms": float(np.median(act)),
        "act_p95_ms": float(np.percentile(act, 95)),
    }
