"""Perception front-ends of the environment: projected (no frames) or a tracker on rendered frames.

- ``projected``: the detector error model on the true view (``sim.sensing``), no rendering;
- ``yolo``, ``kcf``, ``yolo_kcf``, or a tracker plugin (``perception.registry``): the FPV frame is
  rendered every step and handed to the tracker of that name, which sees pixels only: only the
  regions it reads, for a tracker that names them (``Tracker.update_pixels``), the whole frame
  otherwise. Its detector is ``detector.name`` (the shipped YOLO by default, or a plugin
  built with ``detector.options``).
"""

from __future__ import annotations

import json
import math
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from typing import Any, Literal

import numpy as np

from controllers.typed_config import ConfigError, check_floats
from perception.box import Detection
from perception.camera_model import CameraIntrinsics
from perception.camera_motion import CameraMotion
from perception.detector import DETECTION_THRESHOLD, Detector
from perception.pipeline import PipelineConfig, YoloKcfTracker
from perception.registry import make_detector, tracker_class
from perception.tracking import Tracker
from perception.yolo import DEFAULT_WEIGHTS, load_model
from sim.front_end_names import FRONT_ENDS as FRONT_ENDS  # their names, also importable without this module
from sim.lazy_frame import LazyFrame
from sim.sensing import DetectorErrorModel, ProjectedPerception, TargetView


@dataclass(frozen=True)
class DetectorConfig:
    """The rendered front-ends' detector and the confidence threshold every rendered front-end
    applies (the paper's 0.75). ``name``: ``yolo`` (the shipped network: ``weights`` '' = the
    shipped ones, ``backend``, ``threads``), or another detector (``perception.registry``: a
    built-in, an entry point, or ``module:Class``) built with ``options`` as keyword arguments."""

    name: str = "yolo"
    weights: str = ""
    backend: Literal["torch", "onnx"] = "torch"
    threads: int = 1
    threshold: float = DETECTION_THRESHOLD
    options: dict[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        check_floats(self)
        if not 0 < self.threshold < 1:
            raise ConfigError(f"detector.threshold={self.threshold} is invalid: allowed (0, 1)")
        if self.threads < 1:
            raise ConfigError(f"detector.threads={self.threads} is invalid: allowed >= 1")
        if self.name == "yolo" and self.options:
            raise ConfigError(f"detector.options {sorted(self.options)} are for another detector: the shipped "
                             f"YOLO takes detector.weights, backend and threads")
        if self.name != "yolo" and (self.weights or self.backend != "torch" or self.threads != 1):
            raise ConfigError(f"detector.weights, backend and threads are the shipped YOLO's: give "
                             f"{self.name!r} its settings as detector.options.KEY=VALUE")

    def __hash__(self) -> int:  # options is a mapping: hash its JSON (envs are cached per config)
        return hash((self.name, self.weights, self.backend, self.threads, self.threshold,
                     json.dumps(self.options, sort_keys=True, default=repr)))

    @property
    def path(self) -> str:
        return self.weights or str(DEFAULT_WEIGHTS)

    def build(self) -> Detector:
        if self.name == "yolo":
            return make_detector("yolo", {"weights": self.path, "backend": self.backend, "threads": self.threads})
        return make_detector(self.name, dict(self.options))


class FrontEnd:
    """What the env asks of perception: reset per episode, one result per step."""

    source = "none"
    needs_frame = False

    @property
    def apce(self) -> float:
        """The tracker's confidence (APCE) on the latest frame; NaN without a correlation filter."""
        return math.nan

    def reset(self, rng: np.random.Generator) -> None: ...

    def perceive(self, view: TargetView, pixels: Callable[[], LazyFrame],
                 pose: tuple[np.ndarray, np.ndarray] | None = None) -> Detection | None:
        """This step's detection; ``pixels()`` is the step's frame, rendered only where it is read;
        ``pose`` the camera's (centre, world<-optical rotation) when the frame was taken."""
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

    def perceive(self, view: TargetView, pixels: Callable[[], LazyFrame],
                 pose: tuple[np.ndarray, np.ndarray] | None = None) -> Detection | None:
        self._calls += 1
        return self.model.detect(view)

    def calls(self) -> tuple[int, int, int]:
        return self._calls, 0, 0  # it stands in for the detector on every frame


class TrackerFrontEnd(FrontEnd):
    needs_frame = True

    def __init__(self, tracker: Tracker, intrinsics: CameraIntrinsics | None = None) -> None:
        """With ``intrinsics`` the tracker is given the camera's motion since the frame it last
        processed (``PipelineConfig.ego_motion``), if it accepts one (``Tracker.accepts_motion``)."""
        if not tracker.accepts_motion:
            intrinsics = None
        self.tracker = tracker
        self.source = tracker.name
        self.intrinsics = intrinsics
        self._last_pose: tuple[np.ndarray, np.ndarray] | None = None

    def reset(self, rng: np.random.Generator) -> None:
        self.tracker.reset()
        self._last_pose = None

    def perceive(self, view: TargetView, pixels: Callable[[], LazyFrame],
                 pose: tuple[np.ndarray, np.ndarray] | None = None) -> Detection | None:
        if self.intrinsics is None or pose is None:
            return self.tracker.update_pixels(pixels())
        last, self._last_pose = self._last_pose, pose
        motion = None if last is None else CameraMotion.between(last[1], pose[1], self.intrinsics, last[0], pose[0])
        return self.tracker.update_pixels(pixels(), motion)  # type: ignore[call-arg]  # accepts_motion

    @property
    def apce(self) -> float:
        return self.tracker.last_apce

    def calls(self) -> tuple[int, int, int]:
        s = self.tracker.stats
        kcf = s["kcf_accepts"] + s["rejected_physics"] + s["rejected_apce"] + s["rejected_appearance"]
        return s["yolo_frame_calls"], s["yolo_region_calls"], kcf


def make_front_end(name: str, sensing: DetectorErrorModel, detector: DetectorConfig,
                   pipeline: PipelineConfig, intrinsics: CameraIntrinsics) -> FrontEnd:
    if name == "projected":
        return ProjectedFrontEnd(sensing, intrinsics.width, intrinsics.height)
    cls = tracker_class(name)
    found = detector.build()
    motion = intrinsics if pipeline.ego_motion else None
    if cls is YoloKcfTracker:
        return TrackerFrontEnd(YoloKcfTracker(found, replace(pipeline, threshold=detector.threshold)), motion)
    return TrackerFrontEnd(cls(found, detector.threshold), motion)  # type: ignore[call-arg]  # the plugin contract


def check_front_end(name: str, detector: DetectorConfig) -> None:
    """Fail now, in the calling process, on a front-end a worker would fail to build (weights missing,
    corrupt or not YOLO weights; a plugin that does not import or refuses its options): a study must
    not start, or write anything, with a front-end it cannot build."""
    if name == "projected":
        return
    tracker_class(name)
    if detector.name == "yolo":
        load_model(detector.path)
    else:
        detector.build()
