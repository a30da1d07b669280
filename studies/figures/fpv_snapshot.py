"""One FPV frame of an episode with the true box (green) and the perceived box (orange) drawn on it,
upscaled pixel for pixel for a page (``chasebench episode --snapshot STEP``)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import cv2
import numpy as np

TRUE_BGR, PERCEIVED_BGR = (60, 200, 60), (0, 140, 255)


class FpvSnapshot:
    """An ``observer`` for ``run_episode`` that keeps the frame of call ``step`` (the reset is call 0),
    or the last one when the episode ends sooner."""

    def __init__(self, step: int, scale: int = 2) -> None:
        if step < 0 or scale < 1:
            raise ValueError(f"--snapshot {step} is invalid: allowed >= 0")
        self.step, self.scale = step, scale
        self.calls = 0
        self.image: np.ndarray | None = None
        self.t = self.distance = float("nan")

    def __call__(self, env: Any, info: dict[str, Any]) -> None:
        index, self.calls = self.calls, self.calls + 1
        if index > self.step:
            return
        s = self.scale
        image = cv2.cvtColor(env.frame().rgb, cv2.COLOR_RGB2BGR)
        image = cv2.resize(image, None, fx=s, fy=s, interpolation=cv2.INTER_NEAREST)
        for box, color in ((info["truth"].box, TRUE_BGR), (info["measurement"].box, PERCEIVED_BGR)):
            if box is not None:
                x0, y0, x1, y1 = (round(float(s * v)) for v in box.as_tuple())
                cv2.rectangle(image, (x0 - s, y0 - s), (x1 + s, y1 + s), color, 1)
        self.image, self.t, self.distance = image, float(env.t), float(info["truth"].distance)

    def save(self, path: Path) -> Path:
        """Write the kept frame as PNG."""
        if self.image is None:
            raise OSError("no frame was kept: the episode produced no steps")
        path.parent.mkdir(parents=True, exist_ok=True)
        if not cv2.imwrite(str(path), self.image):
            raise OSError(f"OpenCV cannot write {path}")
        return path
