"""Detector latency per frame at the default camera resolution, one thread: torch eager vs ONNX.

    python benchmarks/detector_speed.py [--weights perception/data/yolo_tiny.pt] [--frames 200]

Frames are rendered from the simulator (the target in view), so decoding and NMS see a real
load. Prints median and 95th percentile milliseconds per frame, preprocessing to boxes, on the
whole frame and on the YOLO-KCF pipeline's smallest re-detection region (a 96 px square).
"""

from __future__ import annotations

import argparse
import os
import time

os.environ.setdefault("OMP_NUM_THREADS", "1")

import numpy as np

from perception.pipeline import PipelineConfig
from perception.yolo import DEFAULT_WEIGHTS, YoloDetector
from sim import ActiveTrackingEnv


def frames(n: int) -> list[np.ndarray]:
    env = ActiveTrackingEnv()
    env.reset(seed=0)
    out = []
    rng = np.random.default_rng(0)
    for _ in range(n):
        env.step(rng.uniform(-0.2, 0.2, 4).astype(np.float32))
        out.append(env.frame().rgb)
    env.close()
    return out


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--weights", default=str(DEFAULT_WEIGHTS))
    p.add_argument("--frames", type=int, default=200)
    args = p.parse_args()
    images = frames(args.frames)
    h, w = images[0].shape[:2]
    print(f"{w}x{h} frames, 1 thread, {args.frames} frames (after 20 warm-up)\n")
    side = PipelineConfig().redetect_side
    regions = [np.ascontiguousarray(img[(h - side) // 2:(h + side) // 2, (w - side) // 2:(w + side) // 2])
               for img in images]
    print("| backend | input | median ms | p95 ms |")
    print("| --- | --- | --- | --- |")
    for backend in ("torch", "onnx"):
        det = YoloDetector(args.weights, backend=backend, threads=1)
        for name, batch in ((f"{w}x{h} frame", images), (f"{side} px region", regions)):
            for img in batch[:20]:
                det.detect(img)
            times = []
            for img in batch:
                t0 = time.perf_counter()
                det.detect(img)
                times.append((time.perf_counter() - t0) * 1e3)
            print(f"| {backend} | {name} | {np.median(times):.2f} | {np.percentile(times, 95):.2f} |")


if __name__ == "__main__":
    main()
