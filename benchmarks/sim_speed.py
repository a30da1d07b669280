"""Environment steps per second, one process, per perception mode, and real-time factor.

    python benchmarks/sim_speed.py [--steps 2000] [--repeats 3]

Modes: projected (no rendering); the whole FPV frame rendered every step on top of it (what a
frame-based front-end costs before its own work); the full pipeline (YOLO-KCF, one thread) with
whole frames (``env.camera.roi=false``) and with the default region rendering, where only the
pixels the tracker reads are drawn. The PID flies (so the tracker sees a tracked target, as in a
study); an episode that ends is reset, and reset time is excluded from steps/s. Prints a markdown
table (median of the repeats) with each mode's steps/s as a fraction of projected perception's, and
what starting an episode costs: a reset and its first step (where a rendered mode builds the
scenery it first sees), the median of 8 seeds. In a repeat every mode flies the same episodes
(repeat k starts at seed k), the four taking turns 100 steps at a time; the fraction is the median
over repeats of the mode's steps/s over projected perception's in the same repeat.
"""

from __future__ import annotations

import argparse
import dataclasses
import statistics
import time

from controllers.base import ControllerContext, VelocityCommand
from controllers.registry import make
from sim import ActiveTrackingEnv, EnvConfig


class Flight:
    """One mode's env with the PID flying it; ``step`` times one env step (and its frame)."""

    def __init__(self, perception: str, render: bool, roi: bool, seed: int) -> None:
        config = EnvConfig(perception=perception)
        self.env = ActiveTrackingEnv(dataclasses.replace(config, camera=dataclasses.replace(config.camera, roi=roi)))
        self.render, self.seed, self.elapsed = render, seed, 0.0
        self.ctl = make("pid")
        self.info = self._reset(seed)

    def _reset(self, seed: int) -> dict:
        sc = self.env.config.scenario
        _, info = self.env.reset(seed=seed)
        self.ctl.reset(ControllerContext(sc.dt, self.env.intrinsics, sc.desired_distance, self.env.limits, seed))
        return info

    def step(self, i: int) -> None:
        action = self.env.command_to_action(self.ctl.act(self.info["measurement"]))
        t0 = time.perf_counter()
        _, _, term, trunc, self.info = self.env.step(action)
        if self.render:
            self.env.frame()
        self.elapsed += time.perf_counter() - t0
        if term or trunc:
            self.info = self._reset(self.seed + 1000 * (i + 1))


def measure(modes: list[tuple[str, bool, bool]], steps: int, seed: int, block: int = 100) -> list[float]:
    """Steps/s of each (perception, render, roi) mode over the same episodes, the modes flown in
    turn ``block`` steps at a time: this VM's speed drifts by tens of percent over seconds, and
    taking turns every second or two puts every mode through the same drift, while each block
    still runs with its own mode's data in the caches (stepping in turn one step at a time
    slowed projected perception most, by the other modes' cache traffic)."""
    flights = [Flight(perception, render, roi, seed) for perception, render, roi in modes]
    for start in range(0, steps, block):
        for flight in flights:
            for i in range(start, min(start + block, steps)):
                flight.step(i)
    for flight in flights:
        flight.env.close()
    return [steps / flight.elapsed for flight in flights]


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
        for (name, *_), rate in zip(modes, measure([m[1:] for m in modes], args.steps, seed), strict=True):
            rates[name].append(rate)
    starts = {name: start_ms(perception, render, roi, 0) for name, perception, render, roi in modes}
    for name, *_ in modes:
        rate = statistics.median(rates[name])
        paired = statistics.median(r / p for r, p in zip(rates[name], rates["projected"], strict=True))
        print(f"| {name} | {rate:.0f} | {1e3 / rate:.2f} | {rate * sc.dt:.1f}x | {paired:.3f} "
              f"| {starts[name]:.0f} |")


if __name__ == "__main__":
    main()
