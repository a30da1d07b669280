"""KCF and confidence costs on one core: detect and update per window size, APCE, PSR and the
appearance NCC per result.

    python benchmarks/kcf_speed.py [--repeats 500]

The target box is sized so that the padded search window is the given size, with max_window raised
so no resampling happens; the last row is the 100 px window under the default max_window (64), which
the tracker resamples to 64 px before its FFTs (what the pipeline pays for a close target). Frames
are 400 x 300 RGB, what the pipeline gives KCF. Prints median microseconds.

The reference a user would compare with is OpenCV's own KCF (``cv2.TrackerKCF``, in
opencv-contrib) on the same frame and window (a box half the window: its padding is fixed), with
no resizing, on gray pixels, so it solves the same problem; one ``update`` is its detect and its
update. Where its gray-only mode raises (OpenCV 5.1.0 does, "Matrix operand is an empty matrix"),
its default features run instead (gray + colour names, PCA-compressed), and the cell says so.

The project depends on opencv-python-headless, which has no KCF: the column says so when
``cv2.TrackerKCF`` is not importable (``pip install opencv-contrib-python-headless`` in a separate
environment replaces the headless package there; run this script there with the project on
``PYTHONPATH``).
"""

from __future__ import annotations

import argparse
import os
import time

os.environ.setdefault("OMP_NUM_THREADS", "1")

import cv2
import numpy as np

from perception.box import BoundingBox
from perception.confidence import apce, box_patch, ncc, psr
from perception.kcf import Kcf, KcfConfig


def median_us(fn, repeats: int, warmup: int = 50) -> float:
    """Median over ``repeats`` calls after ``warmup`` untimed ones, so no row pays first-call costs
    (the committed table's first row, 48 px, had read slower than its 64 px row)."""
    for _ in range(warmup):
        fn()
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return 1e6 * float(np.median(times))


def opencv_kcf_us(rgb: np.ndarray, window: int, repeats: int) -> tuple[float, str] | None:
    """Median microseconds of OpenCV's KCF ``update`` and the features it ran with, or None without
    opencv-contrib. Gray pixels first; where that mode fails (OpenCV 5.1 raises on it), its defaults."""
    if not hasattr(cv2, "TrackerKCF"):
        return None
    side = window // 2  # OpenCV's window is twice the box, a fixed padding of 1
    h, w = rgb.shape[:2]
    rect = ((w - side) // 2, (h - side) // 2, side, side)
    for mode, gray in (("gray", True), ("gray + colour names (its default)", False)):
        params = cv2.TrackerKCF_Params()  # type: ignore[attr-defined]  # contrib only, checked above
        params.resize = False
        params.max_patch_size = window * window
        if gray:
            params.desc_npca, params.desc_pca, params.compress_feature = cv2.TrackerKCF_GRAY, 0, False  # type: ignore[attr-defined]
        tracker = cv2.TrackerKCF_create(params)  # type: ignore[attr-defined]
        try:
            tracker.init(rgb, rect)
            for _ in range(3):  # the gray-only failure shows on a later frame, not the first
                tracker.update(rgb)
        except cv2.error:
            continue
        return median_us(lambda t=tracker: t.update(rgb), repeats), mode
    return None


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--repeats", type=int, default=500)
    args = p.parse_args()
    rng = np.random.default_rng(0)
    frame = rng.integers(0, 256, (300, 400, 3), dtype=np.uint8)
    kcf_state = "present" if hasattr(cv2, "TrackerKCF") else "absent (no opencv-contrib)"
    print(f"OpenCV {cv2.__version__}, cv2.TrackerKCF {kcf_state}")
    print("| window px | detect us | update us | detect + update us | OpenCV KCF update us "
          "| APCE us | PSR us | NCC us |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- |")
    for window, max_window in ((48, 128), (64, 128), (100, 128), (100, KcfConfig().max_window)):
        cfg = KcfConfig(max_window=max_window)
        side = window / (1 + cfg.padding)
        kcf = Kcf(cfg)
        kcf.init(frame, BoundingBox(200 - side / 2, 150 - side / 2, 200 + side / 2, 150 + side / 2))
        res = kcf.detect(frame)
        template = box_patch(frame, res.box)
        det = median_us(lambda k=kcf: k.detect(frame), args.repeats)
        upd = median_us(lambda k=kcf, r=res: k.update(frame, r.box), args.repeats)
        a = median_us(lambda r=res: apce(r.response), args.repeats)
        s = median_us(lambda r=res: psr(r.response), args.repeats)
        n = median_us(lambda r=res, t=template: ncc(box_patch(frame, r.box), t), args.repeats)
        ref = opencv_kcf_us(frame, window, args.repeats)
        tw, th = kcf.template_size
        ref_cell = "-" if ref is None else f"{ref[0]:.0f} ({ref[1]})"
        size = f"{window}x{window}" + ("" if (tw, th) == (window, window) else f" -> {tw}x{th}")
        print(f"| {size} | {det:.0f} | {upd:.0f} | {det + upd:.0f} | {ref_cell} | {a:.0f} | {s:.0f} | {n:.0f} |")


if __name__ == "__main__":
    main()
