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
from studies.harness.metrics import EpisodeRecord, StepLog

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
    """Appends one row per ``add``; ``log()`` is what the built-in metrics need, ``arrays()`` the
    trajectory, ``record()`` what every metric reads. The trajectory's other columns are kept only
    with ``trajectory`` or ``states`` (a user metric reads them; they cost memory and time every step)."""

    def __init__(self, intrinsics: CameraIntrinsics, limits: np.ndarray, trajectory: bool,
                 states: bool = False) -> None:
        self.k, self.limits, self.trajectory = intrinsics, limits, trajectory
        self.full = trajectory or states
        self.rows: dict[str, list[Any]] = {c: [] for c in (*TRAJECTORY, "detected", "effort", "target_velocity")}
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
        if self.full:
            r["t"].append(t)
            r["target_velocity"].append(truth.target_velocity)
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

    def record(self, desired_distance: float, dt: float, termination: str) -> EpisodeRecord:
        """The control steps as a metric reads them (without ``states``, the per-step arrays are empty)."""
        log = self.log()
        if not self.full:
            return EpisodeRecord(log, desired_distance, dt, termination)
        r = self.rows

        def column(name: str, width: int) -> np.ndarray:
            return np.asarray(r[name][1:], dtype=np.float64).reshape(-1, width)

        return EpisodeRecord(log, desired_distance, dt, termination, np.asarray(r["t"][1:], dtype=np.float64),
                             column("chaser_position", 3), column("target_position", 3),
                             column("target_velocity", 3), column("box", 4), column("true_box", 4),
                             column("command", 4))

    def arrays(self) -> dict[str, np.ndarray]:
        return {c: np.asarray(self.rows[c]) for c in TRAJECTORY}
