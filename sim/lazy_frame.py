"""The step's FPV frame, rendered on demand: only the regions perception asks for, or all of it.

With ``camera.roi`` (the default) each ``need`` outside what is already rendered renders that
rectangle alone (``FpvCamera.render(rect=...)``, scenery tiles outside its view hidden); ``whole``
renders the full frame once, for a whole-frame search, a video or a data set. Without ``roi`` the
first ``need`` renders the whole frame, as before regions existed. ``render_s`` is the wall time
spent rendering, which a hardware profile must not bill to perception.

The segmentation is kept only from a whole-frame render: ``frame()``, the one reader, renders the
whole frame first, so the regions' segmentations would never be read (filling a frame-sized label
buffer with -1 and copying each region's labels into it cost about 20 us a step).
"""

from __future__ import annotations

import time
from collections.abc import Callable

import numpy as np

from perception.pixels import pixel_span
from sim.camera import Frame, Rect


class LazyFrame:
    def __init__(self, render: Callable[[Rect | None], Frame], width: int, height: int, roi: bool = True) -> None:
        self._render = render
        self.width, self.height, self.roi = width, height, roi
        self._rgb: np.ndarray | None = None
        self._seg: np.ndarray | None = None
        self._done: list[Rect] = []
        self._complete = False
        self.renders: list[Rect] = []
        self.render_s = 0.0

    @property
    def rgb(self) -> np.ndarray:
        if self._rgb is None:
            self._rgb = np.zeros((self.height, self.width, 3), dtype=np.uint8)
        return self._rgb

    def need(self, x0: float, y0: float, x1: float, y1: float) -> None:
        if self._complete:
            return
        if not self.roi:
            self.whole()
            return
        (i0, i1), (j0, j1) = pixel_span(x0, x1, self.width), pixel_span(y0, y1, self.height)
        if any(a <= i0 and b <= j0 and i1 <= c and j1 <= d for a, b, c, d in self._done):
            return
        self._paste((i0, j0, i1, j1))

    def whole(self) -> np.ndarray:
        if not self._complete:
            self._paste(None)
            self._complete = True
        return self.rgb

    def frame(self) -> Frame:
        """The whole frame and its segmentation (rendered if it was not yet)."""
        rgb = self.whole()
        assert self._seg is not None
        return Frame(rgb, self._seg)

    def _paste(self, rect: Rect | None) -> None:
        t0 = time.perf_counter()
        part = self._render(rect)
        self.render_s += time.perf_counter() - t0
        x0, y0, x1, y1 = rect or (0, 0, self.width, self.height)
        if rect is None:
            self._seg = part.segmentation
        if rect is None and self._rgb is None:
            self._rgb = part.rgb
        else:  # into the buffer that callers may hold
            self.rgb[y0:y1, x0:x1] = part.rgb
        self._done.append((x0, y0, x1, y1))
        self.renders.append((x0, y0, x1, y1))
