"""The detector interface: an RGB frame in, target detections out (best first)."""

from __future__ import annotations

from abc import ABC, abstractmethod
from pathlib import Path

import numpy as np

from perception.box import Detection
from perception.weights_file import CorruptWeightsError


class WeightsError(FileNotFoundError):
    """A weights file is missing, unreadable or of the wrong kind; the message names the path."""


class CorruptDetectorWeightsError(WeightsError, CorruptWeightsError):
    """Detector weights whose bytes are not the ones written (a failed CRC, or not the card's sha256)."""

    def __init__(self, message: str, path: Path) -> None:
        WeightsError.__init__(self, message)
        self.path = path

    def __str__(self) -> str:
        return str(self.args[0])

    __reduce__ = CorruptWeightsError.__reduce__  # ahead of OSError's, which passes ``args`` alone


DETECTION_THRESHOLD = 0.75  # the paper's detector confidence threshold: the one default of every user


class Detector(ABC):
    """Finds the target in a frame. Implementations: ``YoloDetector`` and adapters.

    ``detect`` returns every detection above the detector's own floor, sorted by confidence
    (highest first); callers apply their confidence threshold (``DETECTION_THRESHOLD`` by default).
    """

    source: str = "detector"

    @abstractmethod
    def detect(self, image: np.ndarray) -> list[Detection]:
        """``image``: (H, W, 3) uint8 RGB."""

    def best(self, image: np.ndarray, threshold: float) -> Detection | None:
        """The most confident detection at or above ``threshold``, or None."""
        dets = self.detect(image)
        return dets[0] if dets and dets[0].confidence >= threshold else None
