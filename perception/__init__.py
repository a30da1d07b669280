"""Images to target bounding boxes. A leaf package: it never imports sim or studies.

The light types load at import; the detector and trackers (torch, OpenCV) load on first use.
"""

from importlib import import_module

from perception.box import BoundingBox, Detection
from perception.camera_model import CameraIntrinsics

_LAZY = {
    "Detector": "perception.detector",
    "YoloDetector": "perception.yolo",
    "Tracker": "perception.tracking",
    "YoloTracker": "perception.tracking",
    "KcfTracker": "perception.tracking",
    "YoloKcfTracker": "perception.pipeline",
    "TargetEstimator": "perception.estimator",
}

__all__ = ["BoundingBox", "CameraIntrinsics", "Detection", *_LAZY]


def __getattr__(name: str):
    if name in _LAZY:
        return getattr(import_module(_LAZY[name]), name)
    raise AttributeError(f"module 'perception' has no attribute {name!r}")
