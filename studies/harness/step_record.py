"""One episode's steps, recorded once: the metrics' columns and the trajectory plots and replays use.

Row 0 is the state at reset (the trajectory starts there); the metrics count the control steps,
rows 1 on. Every column is read from the step's ``info`` in one place, so a metric and a plot of
the same quantity cannot disagree.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from perception.camera_model import CameraIntrinsics
from sim.env import Truth
from studies.harness.metrics import StepLog

TRAJECTORY = ("t", "chaser_position", "target_position", "distance", "box", "true_box", "source", "command",
              "reward_terms", "in_view", "centering_px", "apce", "age")
_NAN4 = (math.nan,) * 4


def centering_px(truth: Truth, k: CameraIntrinsics) -> float:
    """Pixel distance of the target's true box centre from the image centre (NaN out of view)."""
    if truth.in_view and truth.box is not None and truth.view.full_box is not None:
        u, v = truth.view.full_box.center
        return math.hypot(u - k.cx, v - k.cy)
    return math.nan


class StepRecord:
    """Appends one row per ``add``; ``log()`` is what the metrics need, ``arrays()`` the trajectory,
    whose other columns are kept only with ``trajectory`` (they cost memory and time every step)."""

    def __init__(self, intrinsics: CameraIntrinsics, limits: np.ndarray, trajectory: bool) -> None:
        self.k, self.limits, self.trajectory = intrinsics, limits, trajectory
        self.rows: dict[str, list[Any]] = {c: [] for c in (*TRAJECTORY, "detected", "effort")}
        self.act_ms: list[float] = []
        self.frames = (0, 0)

    def add(self, info: dict[str, Any], t: float) -> None:
        m, truth = info["measurement"], info["truth"]
        r = self.rows
        cmd = info.get("command")
        r["distance"].append(truth.distance)
        r["in_view"].append(truth.in_view)
        r["centering_px"].append(centering_px(truth, self.k))
        r["age"].append(m.age)
        r["detected"].append(m.box is not None)
        applied = cmd.as_array() / self.limits if cmd is not None else np.zeros(4)
        r["effort"].append(float(applied @ applied))
        if self.trajectory:
            r["t"].append(t)
            r["chaser_position"].append(truth.chaser_position)
            r["target_position"].append(truth.target_position)
            r["box"].append(m.box.as_tuple() if m.box else _NAN4)
            r["true_box"].append(truth.box.as_tuple() if truth.box else _NAN4)
            r["source"].append(m.source)
            r["command"].append(cmd.as_array() if cmd is not None else np.full(4, math.nan))
            terms = info.get("reward_terms")
            r["reward_terms"].append((terms.alignment, terms.distance, terms.continuity) if terms else (0.0,) * 3)
            apce = info.get("apce")
            r["apce"].append(math.nan if apce is None else apce)
        frames = info.get("frames")
        if frames:
            self.frames = (frames["processed"], frames["dropped"])

    def log(self) -> StepLog:
        """The control steps (row 0, the reset, is not one)."""
        r = self.rows
        return StepLog(r["distance"][1:], r["in_view"][1:], r["detected"][1:], r["centering_px"][1:],
                       r["effort"][1:], self.act_ms, r["age"][1:], self.frames)

    def arrays(self) -> dict[str, np.ndarray]:
        return {c: np.asarray(self.rows[c]) for c in TRAJECTORY}
