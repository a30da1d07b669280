"""act() latency of every registered controller on the same recorded measurement stream.

    python benchmarks/controller_latency.py [--steps 600] [--seed 0]

The stream is recorded once from a projected-perception nominal episode flown by the PID (with
its dropouts), then replayed open-loop through each controller (reset first). Prints median and
95th percentile microseconds, one thread.
"""

from __future__ import annotations

import argparse
import os
import time

os.environ.setdefault("OMP_NUM_THREADS", "1")

import numpy as np

from controllers.base import ControllerContext
from controllers.registry import BENCHMARK, make
from sim import ActiveTrackingEnv


def record(steps: int, seed: int):
    env = ActiveTrackingEnv()
    sc = env.config.scenario
    ctx = ControllerContext(sc.dt, env.intrinsics, sc.desired_distance, env.limits, seed)
    pilot = make("pid")
    pilot.reset(ctx)
    _, info = env.reset(seed=seed)
    stream = [info["measurement"]]
    for _ in range(steps - 1):
        _, _, term, trunc, info = env.step(env.command_to_action(pilot.act(info["measurement"])))
        stream.append(info["measurement"])
        if term or trunc:
            break
    env.close()
    return stream, ctx


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--steps", type=int, default=600)
    p.add_argument("--seed", type=int, default=0)
    args = p.parse_args()
    stream, ctx = record(args.steps, args.seed)
    detected = sum(m.box is not None for m in stream)
    print(f"{len(stream)} measurements ({detected} with a box), one thread\n")
    print("| controller | median us | p95 us |")
    print("| --- | --- | --- |")
    for name in BENCHMARK:  # the contenders; the privileged reference acts only on the truth a study gives it
        ctl = make(name)
        ctl.reset(ctx)
        times = []
        for m in stream:
            t0 = time.perf_counter()
            ctl.act(m)
            times.append(time.perf_counter() - t0)
        us = 1e6 * np.array(times[5:])
        print(f"| {name} | {np.median(us):.0f} | {np.percentile(us, 95):.0f} |")


if __name__ == "__main__":
    main()
