"""Pixel bounding boxes and detections, the currency between perception and control."""

from __future__ import annotations

import math
from dataclasses import dataclass


@dataclass(frozen=True, slots=True)
class BoundingBox:
    """Axis-aligned box in pixels (u right, v down, origin at the top-left image corner)."""

    xmin: float
    ymin: float
    xmax: float
    ymax: float

    def __post_init__(self) -> None:
        if not (self.xmax >= self.xmin and self.ymax >= self.ymin):
            raise ValueError(f"degenerate box {self}: need xmax >= xmin and ymax >= ymin")

    @property
    def width(self) -> float:
        return self.xmax - self.xmin

    @property
    def height(self) -> float:
        return self.ymax - self.ymin

    @property
    def center(self) -> tuple[float, float]:
        return 0.5 * (self.xmin + self.xmax), 0.5 * (self.ymin + self.ymax)

    @property
    def area(self) -> float:
        return self.width * self.height

    @property
    def size(self) -> float:
        """Apparent size, the geometric mean of width and height (px)."""
        return math.sqrt(self.area)

    def as_tuple(self) -> tuple[float, float, float, float]:
        return self.xmin, self.ymin, self.xmax, self.ymax

    def clipped(self, width: int, height: int) -> BoundingBox | None:
        """The part of the box inside a ``width`` x ``height`` image, or None if nothing is."""
        x0, y0 = max(self.xmin, 0.0), max(self.ymin, 0.0)
        x1, y1 = min(self.xmax, float(width)), min(self.ymax, float(height))
        if x1 <= x0 or y1 <= y0:
            return None
        return BoundingBox(x0, y0, x1, y1)


@dataclass(frozen=True, slots=True)
class Detection:
    """A target box with its confidence in [0, 1] and the source that produced it."""

    box: BoundingBox
    confidence: float
    source: str
