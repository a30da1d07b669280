"""Fit the projected perception's detector error model to the real detector on rendered frames.

    chasebench calibrate-sensing --data data/detector/val --empty data/detector/empty

For each labelled frame the detector's outcome is a hit (confidence >= 0.75 and IoU >= 0.5 with
the true box) or a miss. Fitted by maximum likelihood:

    p(hit) = p_max * sigmoid((size - size50_px) / size_scale_px) * visible ** power

(size = sqrt(w h) of the true box; ``visible`` = inside-image x unoccluded fraction, so one
``power`` serves as both ``border_power`` and ``occlusion_power``). Edge jitter of hits:
sigma = jitter_px + jitter_frac * size, fitted to the mean absolute edge error
(E|e| = sigma sqrt(2/pi) for Gaussian errors). False positives: frames with a box at 0.75 that
matches no target. Writes the fitted fields as YAML (``sensing:`` section, usable with
``--config``) and a measured-vs-fitted table; the defaults of ``DetectorErrorModel`` are these.
"""

from __future__ import annotations

import json
import math
import os

os.environ.setdefault("OMP_NUM_THREADS", "1")

import numpy as np
import yaml
from scipy.optimize import minimize
from scipy.special import expit
from tqdm import tqdm

from controllers.atomic_files import write_text_atomic
from perception.detector import DETECTION_THRESHOLD
from perception.evaluation import iou
from studies.harness.cli import OneLineParser, run_cli
from studies.training.detector_data import add_labelled_set_args, load_rgb, read_labels

THRESHOLD = DETECTION_THRESHOLD


def fit_detection(size: np.ndarray, visible: np.ndarray, hit: np.ndarray) -> dict[str, float]:
    def unpack(x):
        return expit(x[0]), x[1], math.exp(x[2]), math.exp(x[3])

    def nll(x):
        p_max, s50, scale, power = unpack(x)
        p = p_max * expit((size - s50) / scale) * np.power(np.clip(visible, 1e-6, 1.0), power)
        p = np.clip(p, 1e-9, 1 - 1e-9)
        return -float(np.sum(hit * np.log(p) + (1 - hit) * np.log(1 - p)))

    res = minimize(nll, np.array([3.0, 5.0, 0.0, 0.5]), method="Nelder-Mead",
                   options={"maxiter": 4000, "xatol": 1e-6, "fatol": 1e-8})
    p_max, s50, scale, power = unpack(res.x)
    return {"p_max": float(p_max), "size50_px": float(s50), "size_scale_px": float(scale),
            "border_power": float(power), "occlusion_power": float(power)}


def fit_jitter(size: np.ndarray, abs_err: np.ndarray) -> dict[str, float]:
    """sigma = a + b size, by least squares on |e| sqrt(pi/2), both coefficients kept >= 0."""
    target = abs_err * math.sqrt(math.pi / 2)
    a_mat = np.column_stack((np.ones_like(size), size))
    coef = np.linalg.lstsq(a_mat, target, rcond=None)[0]
    if coef[1] < 0:
        coef = np.array([target.mean(), 0.0])
    if coef[0] < 0:
        coef = np.array([0.0, float(target @ size / (size @ size))])
    return {"jitter_px": float(coef[0]), "jitter_frac": float(coef[1])}


def parser() -> OneLineParser:
    p = OneLineParser(prog="calibrate_sensing.py", description=__doc__.split("\n\n")[0])
    add_labelled_set_args(p, "--data", "data/detector/val", "runs/calibration")
    return p


def main(argv: list[str] | None = None) -> int:
    args = parser().parse_args(argv)
    from perception.yolo import DEFAULT_WEIGHTS, YoloDetector
    from studies.training.dataset_cache import DEFAULT_SETS, ensure_set

    det = YoloDetector(args.weights or DEFAULT_WEIGHTS, threads=1)  # bad weights fail before any set is rendered
    for folder in (args.data, args.empty):
        if folder in DEFAULT_SETS:
            ensure_set(folder)
    labels = read_labels(args.data) + (read_labels(args.empty) if args.empty else [])
    size, visible, hit, err_size, abs_err = [], [], [], [], []
    false_frames = 0
    for lab in tqdm(labels, desc="frames", unit="frame"):
        dets = [d for d in det.detect(load_rgb(lab.image)) if d.confidence >= THRESHOLD]
        matched = None
        if lab.box is not None:
            matched = next((d for d in dets if iou(d.box, lab.box) >= 0.5), None)
            size.append(lab.box.size)
            visible.append(lab.visible)
            hit.append(matched is not None)
            if matched is not None:
                e = np.subtract(matched.box.as_tuple(), lab.box.as_tuple())
                err_size.extend([lab.box.size] * 4)
                abs_err.extend(np.abs(e))
        false_frames += any(d is not matched for d in dets)
    size_a, vis_a, hit_a = np.array(size), np.array(visible), np.array(hit, dtype=float)
    fitted = {**fit_detection(size_a, vis_a, hit_a), **fit_jitter(np.array(err_size), np.array(abs_err)),
              "false_positive_rate": false_frames / len(labels), "confidence_threshold": THRESHOLD}
    fitted = {k: round(v, 4) for k, v in fitted.items()}
    rows = []
    for lo, hi in ((0, 4), (4, 6), (6, 8), (8, 12), (12, 20), (20, 1000)):
        sel = (size_a >= lo) & (size_a < hi) & (vis_a >= 0.99)
        if sel.any():
            model = fitted["p_max"] * expit((size_a[sel] - fitted["size50_px"]) / fitted["size_scale_px"])
            rows.append({"size_px": f"{lo}-{hi}", "n": int(sel.sum()), "measured": float(hit_a[sel].mean()),
                         "fitted": float(model.mean())})
    args.out.mkdir(parents=True, exist_ok=True)
    command = f"chasebench calibrate-sensing --data {args.data} --empty {args.empty}"
    write_text_atomic(args.out / "sensing.yaml", yaml.safe_dump({"env": {"sensing": fitted}}, sort_keys=False)
                      + f"# {command}\n")
    write_text_atomic(args.out / "calibration.json", json.dumps({"fitted": fitted, "by_size": rows,
                                                                 "frames": len(labels), "command": command},
                                                                indent=2) + "\n")
    print("| size px | frames (fully visible) | measured hit rate | fitted |\n| --- | --- | --- | --- |")
    for r in rows:
        print(f"| {r['size_px']} | {r['n']} | {r['measured']:.3f} | {r['fitted']:.3f} |")
    print("\n" + yaml.safe_dump(fitted, sort_keys=False) + f"wrote {args.out}/sensing.yaml")
    return 0


if __name__ == "__main__":
    run_cli("calibrate_sensing.py", main)
