"""What a tracker reads a frame through: pixels that may be rendered only where it asks.

A tracker that overrides ``Tracker.update_pixels`` receives a ``Pixels`` instead of an array. It
calls ``need`` with each rectangle before it reads it (``rgb`` holds whole-frame coordinates; outside what
was needed its content is undefined) and ``whole`` before a whole-frame search. A renderer can then
draw only those regions (``sim.lazy_frame``); ``WholeFrame`` wraps an ordinary array, so the same
tracker code runs on recorded frames.
"""

from __future__ import annotations

import math
from typing import Protocol

import numpy as np


class Pixels(Protocol):
    @property
    def rgb(self) -> np.ndarray:
        """(H, W, 3) uint8, valid inside every rectangle passed to ``need`` so far."""
        ...

    def need(self, x0: float, y0: float, x1: float, y1: float) -> None:
        """Make the pixels that meet [x0, x1] x [y0, y1] (frame pixels, clipped to the frame) valid."""
        ...

    def whole(self) -> np.ndarray:
        """The whole frame, every pixel valid."""
        ...


class WholeFrame:
    """An array that is all there already."""

    def __init__(self, rgb: np.ndarray) -> None:
        self._rgb = rgb

    @property
    def rgb(self) -> np.ndarray:
        return self._rgb

    def need(self, x0: float, y0: float, x1: float, y1: float) -> None:
        return None

    def whole(self) -> np.ndarray:
        return self._rgb


def pixel_span(lo: float, hi: float, size: int) -> tuple[int, int]:
    """The pixel indices [i0, i1) that meet the continuous span [lo, hi], clipped to [0, size),
    with one pixel of margin for bilinear reads (``cv2.getRectSubPix``)."""
    i0 = min(max(math.floor(lo) - 1, 0), size - 1)
    i1 = max(min(math.ceil(hi) + 2, size), i0 + 1)
    return i0, i1
