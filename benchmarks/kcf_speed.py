"""KCF and confidence costs on one core: detect and update per window size, APCE, PSR and the
appearance NCC per result.

    python benchmarks/kcf_speed.py [--repeats 500]

The target box is sized so that the padded search window is the given size (max_window raised so
no resampling happens). Frames are 400 x 300 RGB, what the pipeline gives KCF. Prints median
microseconds.
"""

from __future__ import annotations

import argparse
import os
import time

os.environ.setdefault("OMP_NUM_THREADS", "1")

import numpy as np

from perception.box import BoundingBox
from perception.confidence import apce, box_patch, ncc, psr
from perception.kcf import Kcf, KcfConfig


def median_us(fn, repeats: int) -> float:
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return 1e6 * float(np.median(times))


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--repeats", type=int, default=500)
    args = p.parse_args()
    rng = np.random.default_rng(0)
    frame = rng.integers(0, 256, (300, 400, 3), dtype=np.uint8)
    print("| window px | detect us | update us | APCE us | PSR us | NCC us |")
    print("| --- | --- | --- | --- | --- | --- |")
    for window in (48, 64, 100):
        cfg = KcfConfig(max_window=128)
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
        tw, th = kcf.template_size
        print(f"| {tw}x{th} | {det:.0f} | {upd:.0f} | {a:.0f} | {s:.0f} | {n:.0f} |")


if __name__ == "__main__":
    main()
