"""Use Ultralytics YOLO weights as a chasebench ``Detector`` (Ultralytics is never a dependency).

    from perception.ultralytics_adapter import UltralyticsDetector
    det = UltralyticsDetector("my_drone_yolov8n.pt", class_id=0)

Frames are RGB; Ultralytics expects BGR numpy images, so they are flipped here. Only boxes of
``class_id`` (None: any class) are returned, best first.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from perception.box import BoundingBox, Detection
from perception.detector import Detector, WeightsError


class UltralyticsDetector(Detector):
    source = "ultralytics"

    def __init__(self, weights: str | Path, class_id: int | None = 0, device: str = "cpu") -> None:
        try:
            from ultralytics import YOLO
        except ImportError as exc:
            raise ImportError("UltralyticsDetector needs the ultralytics package: pip install ultralytics") from exc
        path = Path(weights)
        if not path.is_file():
            raise WeightsError(f"Ultralytics weights {path} do not exist")
        self.model = YOLO(str(path))
        self.class_id = class_id
        self.device = device

    def detect(self, image: np.ndarray) -> list[Detection]:
        result = self.model.predict(image[:, :, ::-1], device=self.device, verbose=False)[0]
        out = []
        for xyxy, conf, cls in zip(result.boxes.xyxy.tolist(), result.boxes.conf.tolist(),
                                   result.boxes.cls.tolist(), strict=True):
            if self.class_id is None or int(cls) == self.class_id:
                out.append(Detection(BoundingBox(*map(float, xyxy)), float(conf), self.source))
        return sorted(out, key=lambda d: -d.confidence)
