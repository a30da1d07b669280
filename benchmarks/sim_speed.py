"""Environment steps per second, one process, per perception mode, and real-time factor.

    python benchmarks/sim_speed.py [--steps 2000] [--repeats 3]

Modes: projected (no rendering); the whole FPV frame rendered every step on top of it (what a
frame-based front-end costs before its own work); the full pipeline (YOLO-KCF, one thread) with
whole frames (``env.camera.roi=false``) and with the default region rendering, where only the
pixels the tracker reads are drawn. The PID flies (so the tracker sees a tracked target, as in a
study); an episode that ends is reset, and reset time is excluded from steps/s. Prints a markdown
table (median of the repeats, every mode measured in each repeat, interleaved) with each mode's
steps/s as a fraction of projected perception's, and what starting an episode costs: a reset and
its first step (where a rendered mode builds the scenery it first sees), the median of 8 seeds.
"""

from __future__ import annotations

import argparse
import dataclasses
import statistics
import time

from controllers.base import ControllerContext, VelocityCommand
from controllers.registry import make
from sim import ActiveTrackingEnv, EnvConfig


def measure(perception: str, render: bool, roi: bool, steps: int, seed: int) -> float:
    config = EnvConfig(perception=perception)
    env = ActiveTrackingEnv(dataclasses.replace(config, camera=dataclasses.replace(config.camera, roi=roi)))
    sc = env.config.scenario
    ctl = make("pid")

    def reset(s: int):
        _, info = env.reset(seed=s)
        ctl.reset(ControllerContext(sc.dt, env.intrinsics, sc.desired_distance, env.limits, s))
        return info

    info = reset(seed)
    elapsed = 0.0
    for i in range(steps):
        action = env.command_to_action(ctl.act(info["measurement"]))
        t0 = time.perf_counter()
        _, _, term, trunc, info = env.step(action)
        if render:
            env.frame()
        elapsed += time.perf_counter() - t0
        if term or trunc:
            info = reset(seed + 1000 * (i + 1))
    env.close()
    return steps / elapsed


def start_ms(perception: str, render: bool, roi: bool, seed: int, episodes: int = 8) -> float:
    """Median wall time of ``env.reset`` plus the first step (and its frame, with ``render``)."""
    config = EnvConfig(perception=perception)
    env = ActiveTrackingEnv(dataclasses.replace(config, camera=dataclasses.replace(config.camera, roi=roi)))
    hover = env.command_to_action(VelocityCommand())
    env.reset(seed=seed)  # the first reset also loads the detector and builds caches: not counted
    times = []
    for i in range(episodes):
        t0 = time.perf_counter()
        env.reset(seed=seed + 100 * (i + 1))
        env.step(hover)
        if render:
            env.frame()
        times.append(time.perf_counter() - t0)
    env.close()
    return 1e3 * statistics.median(times)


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
    print("| mode | steps/s | ms/step | real-time factor | of projected | episode start (ms) |")
    print("| --- | --- | --- | --- | --- | --- |")
    modes = (("projected", "projected", False, True),
             ("whole frame rendered (projected + frame)", "projected", True, True),
             ("full pipeline, whole frames (roi off)", "yolo_kcf", False, False),
             ("full pipeline, regions (roi on, default)", "yolo_kcf", False, True))
    rates: dict[str, list[float]] = {name: [] for name, *_ in modes}
    for seed in range(args.repeats):
        for name, perception, render, roi in modes:
            n = args.steps if perception == "projected" and not render else args.steps // 4
            rates[name].append(measure(perception, render, roi, n, seed))
    starts = {name: start_ms(perception, render, roi, 0) for name, perception, render, roi in modes}
    base = statistics.median(rates["projected"])
    for name, *_ in modes:
        rate = statistics.median(rates[name])
        print(f"| {name} | {rate:.0f} | {1e3 / rate:.2f} | {rate * sc.dt:.1f}x | {rate / base:.3f} "
              f"| {starts[name]:.0f} |")


if __name__ == "__main__":
    main()
