"""Reading the rendered detector datasets (``labels.csv`` + images) written by ``sim.datasets``."""

from __future__ import annotations

import argparse
import csv
from dataclasses import dataclass
from pathlib import Path

import cv2
import numpy as np
from scipy.spatial.transform import Rotation

from perception.box import BoundingBox


@dataclass(frozen=True)
class Label:
    image: Path
    sequence: str
    frame: int
    box: BoundingBox | None
    visible: float
    distance: float
    camera: tuple[np.ndarray, np.ndarray] | None = None  # centre (world), world<-optical rotation


def read_labels(folder: Path) -> list[Label]:
    path = folder / "labels.csv"
    if not path.is_file():
        raise FileNotFoundError(f"{path} does not exist: make the set with chasebench make-dataset")
    out = []
    with path.open() as fh:
        for row in csv.DictReader(fh):
            box = (BoundingBox(*(float(row[k]) for k in ("xmin", "ymin", "xmax", "ymax")))
                   if row["present"] == "1" else None)
            camera = None
            if row.get("cam_qw"):
                camera = (np.array([float(row[k]) for k in ("cam_x", "cam_y", "cam_z")]),
                          Rotation.from_quat([float(row[k]) for k in ("cam_qx", "cam_qy", "cam_qz", "cam_qw")])
                          .as_matrix())
            out.append(Label(folder / "images" / row["image"], row["sequence"], int(row["frame"]), box,
                             float(row["visible"]), float(row["distance"]), camera))
    return out


def load_rgb(path: Path) -> np.ndarray:
    img = cv2.imread(str(path), cv2.IMREAD_COLOR)
    if img is None:
        raise FileNotFoundError(f"{path} is missing or unreadable")
    return cv2.cvtColor(img, cv2.COLOR_BGR2RGB)


def add_labelled_set_args(parser: argparse.ArgumentParser, set_flag: str, set_default: str, out_default: str) -> None:
    """The options of a command line that runs the detector over a labelled set: the weights, the
    set, the target-free set and the output folder. ``--weights`` None stands for the shipped
    detector's (``perception.yolo.DEFAULT_WEIGHTS``, not imported here: a command's --help loads no torch)."""
    parser.add_argument("--weights", type=Path, default=None, help="detector weights (default: the shipped ones)")
    parser.add_argument(set_flag, type=Path, default=Path(set_default))
    parser.add_argument("--empty", type=Path, default=Path("data/detector/empty"))
    parser.add_argument("--out", type=Path, default=Path(out_default))
