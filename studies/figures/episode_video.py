"""An MP4 of the FPV camera with the perception overlay, written frame by frame as the episode runs.

Overlay: the true box (green, thin), the perception box coloured by its source (YOLO orange,
KCF cyan, projected magenta), the step's source, APCE and command, and a top-view inset of
both paths (chaser red, target white) centred on the chaser.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import cv2
import numpy as np

TRUE_BGR = (60, 200, 60)
SOURCE_BGR = {"yolo": (0, 140, 255), "kcf": (255, 255, 0), "projected": (255, 0, 255)}
INSET_PX, INSET_RANGE_M = 110, 25.0


class EpisodeVideo:
    """An ``observer`` for ``run_episode``: one video frame per call, the reset included."""

    def __init__(self, path: Path, fps: float = 10.0) -> None:
        self.path = Path(path)
        self.fps = fps
        self.frames = 0
        self._writer: cv2.VideoWriter | None = None
        self._tmp = self.path.with_name(self.path.stem + ".tmp" + self.path.suffix)
        self._trail: list[tuple[np.ndarray, np.ndarray]] = []

    def __call__(self, env: Any, info: dict[str, Any]) -> None:
        image = cv2.cvtColor(env.frame().rgb, cv2.COLOR_RGB2BGR)
        if self._writer is None:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            h, w = image.shape[:2]
            self._writer = cv2.VideoWriter(str(self._tmp), cv2.VideoWriter.fourcc(*"mp4v"), self.fps, (w, h))
            if not self._writer.isOpened():
                raise OSError(f"OpenCV cannot write an MP4 video to {self._tmp}")
        truth, m = info["truth"], info["measurement"]
        self._trail.append((truth.chaser_position[:2].copy(), truth.target_position[:2].copy()))
        draw_overlay(image, truth.box, m.box, m.source, info.get("apce") or math.nan, info.get("command"), m.t)
        draw_inset(image, self._trail, truth.chaser_position[:2])
        self._writer.write(image)
        self.frames += 1

    def abort(self) -> None:
        """Drop a video that will not be finished (the episode raised): nothing half-written stays."""
        if self._writer is not None:
            self._writer.release()
        self._tmp.unlink(missing_ok=True)

    def close(self) -> Path:
        """Finish the file (renamed into place only when complete)."""
        if self._writer is None:
            raise OSError("no frame was written: the episode produced no steps")
        self._writer.release()
        self._tmp.replace(self.path)
        return self.path


def _rect(image: np.ndarray, box: Any, color: tuple[int, int, int], thickness: int) -> None:
    x0, y0, x1, y1 = (round(v) for v in box.as_tuple())
    cv2.rectangle(image, (x0, y0), (x1, y1), color, thickness)


def draw_overlay(image: np.ndarray, true_box: Any, box: Any, source: str, apce: float, command: Any,
                 t: float) -> None:
    if true_box is not None:
        _rect(image, true_box, TRUE_BGR, 1)
    if box is not None:
        _rect(image, box, SOURCE_BGR.get(source, (255, 255, 255)), 2)
    lines = [f"t {t:5.1f} s  {source}", "APCE " + (f"{apce:.1f}" if math.isfinite(apce) else "-")]
    if command is not None:
        lines.append(f"v {command.vx:+.1f} {command.vy:+.1f} {command.vz:+.1f}  "
                     f"yaw {math.degrees(command.yaw_rate):+.0f}")
    for i, text in enumerate(lines):
        org = (6, 16 + 16 * i)
        cv2.putText(image, text, org, cv2.FONT_HERSHEY_SIMPLEX, 0.45, (0, 0, 0), 3, cv2.LINE_AA)
        cv2.putText(image, text, org, cv2.FONT_HERSHEY_SIMPLEX, 0.45, (255, 255, 255), 1, cv2.LINE_AA)


def draw_inset(image: np.ndarray, trail: list[tuple[np.ndarray, np.ndarray]], centre: np.ndarray) -> None:
    """Top view, north up, +-INSET_RANGE_M around the chaser, in the bottom-right corner."""
    h, w = image.shape[:2]
    x0, y0 = w - INSET_PX - 4, h - INSET_PX - 4
    panel = image[y0:y0 + INSET_PX, x0:x0 + INSET_PX]
    panel[:] = (0.35 * panel).astype(np.uint8)
    scale = INSET_PX / (2 * INSET_RANGE_M)

    def px(p: np.ndarray) -> tuple[int, int]:
        d = (p - centre) * scale
        return int(INSET_PX / 2 + d[0]), int(INSET_PX / 2 - d[1])

    for k, color in ((0, (80, 80, 255)), (1, (255, 255, 255))):
        pts = np.array([px(pair[k]) for pair in trail], dtype=np.int32)
        if len(pts) > 1:
            cv2.polylines(panel, [pts], False, color, 1, cv2.LINE_AA)
        cv2.circle(panel, tuple(int(v) for v in pts[-1]), 2, color, -1)
    cv2.rectangle(image, (x0, y0), (x0 + INSET_PX - 1, y0 + INSET_PX - 1), (200, 200, 200), 1)


def stills(video: Path, count: int, out: Path) -> list[Path]:
    """Evenly spaced frames of the video as PNGs (for pages that cannot play MP4)."""
    cap = cv2.VideoCapture(str(video))
    n = int(cap.get(cv2.CAP_PROP_FRAME_COUNT))
    paths = []
    for k in range(count):
        idx = min(n - 1, round((k + 0.5) * n / count))
        cap.set(cv2.CAP_PROP_POS_FRAMES, idx)
        ok, frame = cap.read()
        if ok:
            path = out / f"still_{idx:04d}.png"
            cv2.imwrite(str(path), frame)
            paths.append(path)
    cap.release()
    return paths
