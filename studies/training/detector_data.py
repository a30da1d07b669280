"""Reading the rendered detector datasets (``labels.csv`` + images) written by ``sim.datasets``."""

from __future__ import annotations

import csv
from dataclasses import dataclass
from pathlib import Path

import cv2
import numpy as np

from perception.box import BoundingBox


@dataclass(frozen=True)
class Label:
    image: Path
    sequence: str
    frame: int
    box: BoundingBox | None
    visible: float
    distance: float


def read_labels(folder: Path) -> list[Label]:
    path = folder / "labels.csv"
    if not path.is_file():
        raise FileNotFoundError(f"{path} does not exist: make the set with studies/make_dataset.py")
    out = []
    with path.open() as fh:
        for row in csv.DictReader(fh):
            box = (BoundingBox(*(float(row[k]) for k in ("xmin", "ymin", "xmax", "ymax")))
                   if row["present"] == "1" else None)
            out.append(Label(folder / "images" / row["image"], row["sequence"], int(row["frame"]), box,
                             float(row["visible"]), float(row["distance"])))
    return out


def load_rgb(path: Path) -> np.ndarray:
    img = cv2.imread(str(path), cv2.IMREAD_COLOR)
    if img is None:
        raise FileNotFoundError(f"{path} is missing or unreadable")
    return cv2.cvtColor(img, cv2.COLOR_BGR2RGB)
