"""What the distilled student sees: a short history of the perceived box and the chaser's own odometry.

Only what every non-privileged controller gets (a ``Measurement`` and the ``ControllerContext``), in
units that do not depend on the camera or the limits, so one network serves any image size:

- the box centre as normalised image coordinates ``((u - cx) / fx, (v - cy) / fy)`` (the tangents of
  the bearing and elevation off the optical axis) and its width and height over ``fx`` and ``fy``;
- whether there is a box, and the time since the last one (capped at ``unseen_cap`` s, over it);
- the measured range over the desired distance, and whether there is one;
- the chaser's velocity in its level frame over the limits, its roll and pitch (rad), the result's age (s).

The heading is left out: in the level frame the task does not depend on it. Rows are stacked
oldest-first over ``history`` control steps; the first measurement fills the whole stack.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from controllers.base import ControllerContext, Measurement
from controllers.history_stack import HistoryStack
from controllers.typed_config import ConfigError, check_floats

FEATURES = ("u", "v", "width", "height", "seen", "unseen_s", "range", "ranged", "vx", "vy", "vz",
            "roll", "pitch", "age")


@dataclass(frozen=True)
class StudentObservationConfig:
    history: int = 10  # control steps: 1 s at 10 Hz spans the chaser's velocity lag three times
    unseen_cap: float = 3.0  # s: longer without a box is all the same to the student

    def __post_init__(self) -> None:
        check_floats(self)
        if self.history < 1:
            raise ConfigError(f"observation.history={self.history} is invalid: allowed >= 1")
        if not self.unseen_cap > 0:
            raise ConfigError(f"observation.unseen_cap={self.unseen_cap} is invalid: allowed > 0")

    @property
    def size(self) -> int:
        return self.history * len(FEATURES)


class StudentObservation:
    """Keeps the last ``history`` feature rows of an episode; ``push`` returns them flattened."""

    def __init__(self, config: StudentObservationConfig, context: ControllerContext) -> None:
        self.config = config
        k = context.intrinsics
        self._k = (k.fx, k.fy, k.cx, k.cy)
        self._speed = context.limits.as_array()[:3]
        self._d_star = context.desired_distance
        self._dt = context.dt
        self._history = HistoryStack(config.history, len(FEATURES))
        self._unseen = config.unseen_cap

    def features(self, m: Measurement) -> np.ndarray:
        """One row (``FEATURES``); also advances the time since the last box."""
        fx, fy, cx, cy = self._k
        row = np.zeros(len(FEATURES))
        if m.box is not None:
            u, v = m.box.center
            row[0:5] = ((u - cx) / fx, (v - cy) / fy, m.box.width / fx, m.box.height / fy, 1.0)
            self._unseen = 0.0
        else:
            self._unseen = min(self._unseen + self._dt, self.config.unseen_cap)
        row[5] = self._unseen / self.config.unseen_cap
        if m.range is not None:
            row[6:8] = (m.range / self._d_star, 1.0)
        row[8:11] = np.asarray(m.velocity) / self._speed
        row[11:14] = (m.roll, m.pitch, m.age)
        return row

    def push(self, m: Measurement) -> np.ndarray:
        """This measurement's row appended to the history; the history flattened oldest-first."""
        return self._history.push(self.features(m))
