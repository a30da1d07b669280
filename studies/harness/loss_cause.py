"""Why an episode ended lost: a target that left the camera's view, or perception that missed one in it.

A lost episode ends after ``lost_steps`` steps without a box. If the target's centre was outside the
image (or occluded) on every one of them, perception had nothing to see and the loss is the
controller's; if it was in view on some, perception missed a visible target. Counting this over an
episode's log separates the two, which the kept-to-the-end count alone cannot.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass
from typing import Any

import numpy as np

from sim.config import ScenarioConfig
from studies.harness.episode_log import EpisodeLog

FAR_PX = 20.0  # a box whose centre is this far from the truth's is on something else, not a loose fit
LEFT_VIEW = "left the view"
MISSED = "missed in view"
KEPT = "kept"


@dataclass(frozen=True)
class LossAccount:
    """One episode's frames by what the target did and what perception reported."""

    controller: str
    seed: int
    steps: int
    termination: str
    in_view: int  # steps with the target's centre in the image
    missed: int  # of those, steps without a box
    carried: int  # steps with a box while the target was out of view (an estimate carried on)
    longest_miss: int  # the longest run of consecutive steps in view without a box
    last_in_view: int  # the last step (1-based) with the target in view; 0 if never
    boxed_in_view: int  # steps in view with a box
    box_error_sq: float  # sum over those of the squared centre error against the true box (px^2)
    far_boxes: int  # of those, boxes whose centre is over FAR_PX from the truth's
    visible_at_loss: int  # steps of the final loss window with the target in view (0 unless lost)
    cause: str

    def as_dict(self) -> dict[str, Any]:
        return asdict(self)


def account(log: EpisodeLog) -> LossAccount:
    """Counts over the control steps (the reset row excluded)."""
    in_view = np.asarray(log["in_view"][1:], dtype=bool)
    boxed = np.asarray(log["source"][1:]) != "none"
    lost = log.meta["termination"] == "lost"
    window = int(log.meta.get("lost_steps", ScenarioConfig().lost_steps))  # logs that predate the key
    visible_at_loss = int(in_view[-window:].sum()) if lost else 0
    cause = KEPT if not lost else (LEFT_VIEW if visible_at_loss == 0 else MISSED)
    missed = in_view & ~boxed
    seen = np.flatnonzero(in_view)
    both = in_view & boxed
    box, truth = np.asarray(log["box"][1:])[both], np.asarray(log["true_box"][1:])[both]
    error = np.hypot(*((box[:, 0:2] + box[:, 2:4] - truth[:, 0:2] - truth[:, 2:4]) / 2).T)
    return LossAccount(str(log.meta["controller"]), int(log.meta["seed"]), log.steps, str(log.meta["termination"]),
                       int(in_view.sum()), int(missed.sum()), int((~in_view & boxed).sum()), _longest_run(missed),
                       int(seen[-1]) + 1 if len(seen) else 0, int(both.sum()), float(np.sum(error ** 2)),
                       int(np.sum(error > FAR_PX)), visible_at_loss, cause)


def _longest_run(flags: np.ndarray) -> int:
    """The longest run of True in a boolean array."""
    edges = np.diff(np.concatenate(([0], flags.astype(np.int8), [0])))
    starts, ends = np.flatnonzero(edges == 1), np.flatnonzero(edges == -1)
    return int((ends - starts).max()) if len(starts) else 0
