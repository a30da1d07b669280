"""Detectors and trackers by name: built-ins, an entry-point group, or ``module:Class``.

A detector is any ``perception.detector.Detector``; it is built as ``cls(**options)``. A tracker
is any ``perception.tracking.Tracker`` built as ``cls(detector, threshold)`` (the built-in
``yolo_kcf`` takes its ``PipelineConfig`` instead). Register yours under the entry-point groups
``chasebench.detectors`` / ``chasebench.trackers``, or name them as ``module:Class``.
"""

from __future__ import annotations

from typing import Any

from perception.detector import Detector
from perception.plugins import UnknownPluginError, registered, resolve_class
from perception.tracking import Tracker

DETECTORS: dict[str, str] = {
    "yolo": "perception.yolo:YoloDetector",
    "ultralytics": "perception.ultralytics_adapter:UltralyticsDetector",
}
TRACKERS: dict[str, str] = {
    "yolo": "perception.tracking:YoloTracker",
    "kcf": "perception.tracking:KcfTracker",
    "yolo_kcf": "perception.pipeline:YoloKcfTracker",
}
DETECTOR_GROUP, TRACKER_GROUP = "chasebench.detectors", "chasebench.trackers"


class UnknownDetectorError(UnknownPluginError):
    """A detector or tracker name that resolves to nothing usable."""


def detector_class(name: str) -> type[Detector]:
    return resolve_class(name, DETECTORS, DETECTOR_GROUP, Detector, "detector", UnknownDetectorError)


def tracker_class(name: str) -> type[Tracker]:
    return resolve_class(name, TRACKERS, TRACKER_GROUP, Tracker, "tracker", UnknownDetectorError)


def make_detector(name: str, options: dict[str, Any]) -> Detector:
    """``name``'s class built with ``options`` as keyword arguments; a wrong option is named."""
    cls = detector_class(name)
    try:
        return cls(**options)
    except TypeError as exc:
        raise UnknownDetectorError(f"detector {name!r} does not take options {sorted(options)} ({exc})") from None


def trackers() -> list[str]:
    """Names a front-end accepts without a ``module:Class`` path."""
    return sorted(set(TRACKERS) | set(registered(TRACKER_GROUP)))
