"""Environment steps per second, one process, projected and rendered modes, and real-time factor.

    python benchmarks/sim_speed.py [--steps 2000] [--repeats 3]

Rendered mode renders the default FPV frame every step (what a frame-based perception front-end
costs before its own work). Actions are random in [-0.3, 0.3] of the limits; an episode that
ends is reset, and reset time is excluded. Prints a markdown table (median of the repeats).
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np

from sim import ActiveTrackingEnv


def measure(render: bool, steps: int, seed: int) -> float:
    env = ActiveTrackingEnv()
    env.reset(seed=seed)
    rng = np.random.default_rng(seed)
    actions = rng.uniform(-0.3, 0.3, size=(steps, 4)).astype(np.float32)
    elapsed = 0.0
    for a in actions:
        t0 = time.perf_counter()
        _, _, term, trunc, _ = env.step(a)
        if render:
            env.frame()
        elapsed += time.perf_counter() - t0
        if term or trunc:
            env.reset(seed=int(rng.integers(1 << 30)))
    env.close()
    return steps / elapsed


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--steps", type=int, default=2000)
    p.add_argument("--repeats", type=int, default=3)
    args = p.parse_args()
    env = ActiveTrackingEnv()
    sc, cam = env.config.scenario, env.config.camera
    env.close()
    print(f"control {1 / sc.dt:.0f} Hz, physics {sc.physics_hz:.0f} Hz, camera {cam.width}x{cam.height} "
          f"{cam.hfov_deg:.0f} deg, {args.steps} steps x {args.repeats} repeats (median)\n")
    print("| mode | steps/s | ms/step | real-time factor |")
    print("| --- | --- | --- | --- |")
    for render in (False, True):
        rates = [measure(render, args.steps if not render else args.steps // 4, seed) for seed in range(args.repeats)]
        rate = statistics.median(rates)
        name = "rendered (projected + frame)" if render else "projected"
        print(f"| {name} | {rate:.0f} | {1e3 / rate:.2f} | {rate * sc.dt:.0f}x |")


if __name__ == "__main__":
    main()
