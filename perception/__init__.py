"""Images to target bounding boxes. A leaf package: numpy, OpenCV and torch only."""

from perception.box import BoundingBox, Detection
from perception.camera_model import CameraIntrinsics

__all__ = ["BoundingBox", "CameraIntrinsics", "Detection"]
