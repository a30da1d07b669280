"""Perception front-ends of the environment: projected (no frames) or a tracker on rendered frames.

- ``projected``: the detector error model on the true view (``sim.sensing``), no rendering;
- ``yolo``, ``kcf``, ``yolo_kcf``: the FPV frame is rendered every step and handed to the
  tracker of that name (``perception.tracking`` / ``perception.pipeline``), which sees pixels only.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, replace
from typing import Literal

import numpy as np

from perception.box import Detection
from perception.detector import DETECTION_THRESHOLD
from perception.pipeline import PipelineConfig, YoloKcfTracker
from perception.tracking import KcfTracker, Tracker, YoloTracker
from perception.yolo import DEFAULT_WEIGHTS, YoloDetector, load_model
from sim.camera import Frame
from sim.sensing import DetectorErrorModel, ProjectedPerception, TargetView

FRONT_ENDS = ("projected", "yolo", "kcf", "yolo_kcf")


@dataclass(frozen=True)
class DetectorConfig:
    """The rendered front-ends' detector: weights file ('' = the shipped ones), backend, threads,
    and the confidence threshold every rendered front-end applies (the paper's 0.75)."""

    weights: str = ""
    backend: Literal["torch", "onnx"] = "torch"
    threads: int = 1
    threshold: float = DETECTION_THRESHOLD

    def __post_init__(self) -> None:
        if not 0 < self.threshold < 1:
            raise ValueError(f"detector.threshold={self.threshold} is invalid: allowed (0, 1)")
        if self.threads < 1:
            raise ValueError(f"detector.threads={self.threads} is invalid: allowed >= 1")

    @property
    def path(self) -> str:
        return self.weights or str(DEFAULT_WEIGHTS)


class FrontEnd:
    """What the env asks of perception: reset per episode, one result per step."""

    source = "none"
    needs_frame = False

    @property
    def apce(self) -> float:
        """The tracker's confidence (APCE) on the latest frame; NaN without a correlation filter."""
        return math.nan

    def reset(self, rng: np.random.Generator) -> None: ...

    def perceive(self, view: TargetView, frame: Callable[[], Frame]) -> Detection | None:
        raise NotImplementedError

    def calls(self) -> tuple[int, int, int]:
        """Whole-frame detector, region detector and correlation-filter calls so far this episode
        (what a compute model prices)."""
        raise NotImplementedError


class ProjectedFrontEnd(FrontEnd):
    source = "projected"

    def __init__(self, model: DetectorErrorModel, width: int, height: int) -> None:
        self.model = ProjectedPerception(model, width, height)

    def reset(self, rng: np.random.Generator) -> None:
        self.model.reset(rng)
        self._calls = 0

    def perceive(self, view: TargetView, frame: Callable[[], Frame]) -> Detection | None:
        self._calls += 1
        return self.model.detect(view)

    def calls(self) -> tuple[int, int, int]:
        return self._calls, 0, 0  # it stands in for the detector on every frame


class TrackerFrontEnd(FrontEnd):
    needs_frame = True

    def __init__(self, tracker: Tracker) -> None:
        self.tracker = tracker
        self.source = tracker.name

    def reset(self, rng: np.random.Generator) -> None:
        self.tracker.reset()

    def perceive(self, view: TargetView, frame: Callable[[], Frame]) -> Detection | None:
        return self.tracker.update(frame().rgb)

    @property
    def apce(self) -> float:
        return self.tracker.last_apce

    def calls(self) -> tuple[int, int, int]:
        s = self.tracker.stats
        kcf = s["kcf_accepts"] + s["rejected_physics"] + s["rejected_apce"] + s["rejected_appearance"]
        return s["yolo_frame_calls"], s["yolo_region_calls"], kcf


def make_front_end(name: str, sensing: DetectorErrorModel, detector: DetectorConfig,
                   pipeline: PipelineConfig, width: int, height: int) -> FrontEnd:
    if name == "projected":
        return ProjectedFrontEnd(sensing, width, height)
    if name not in FRONT_ENDS:
        raise ValueError(f"perception={name!r} is invalid: allowed {', '.join(FRONT_ENDS)}")
    yolo = YoloDetector(detector.path, backend=detector.backend, threads=detector.threads)
    if name == "yolo":
        return TrackerFrontEnd(YoloTracker(yolo, detector.threshold))
    if name == "kcf":
        return TrackerFrontEnd(KcfTracker(yolo, detector.threshold))
    return TrackerFrontEnd(YoloKcfTracker(yolo, replace(pipeline, threshold=detector.threshold)))


def check_front_end(name: str, detector: DetectorConfig) -> None:
    """Fail now, in the calling process, on weights a worker would fail to load (missing, corrupt,
    not YOLO weights): a study must not start, or write anything, with a front-end it cannot build."""
    if name != "projected":
        load_model(detector.path)
