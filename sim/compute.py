"""Perception latency in simulated time: a result reaches the controller only once its cost elapsed.

Frames arrive every control step. A front-end that is still busy with an earlier frame drops the
new one; otherwise it processes it now and its result becomes available ``cost`` seconds after the
frame was taken. The controller acts every step on the newest available result, whose ``age`` (now
minus the frame's time) the ``Measurement`` carries. With zero cost every result is available at
once and the env behaves exactly as without the model.

Costs come from a ``HardwareProfile``: ``none`` (zero, the paper's simulation and the default),
``measured`` (each call's own wall time on this machine: realistic, not reproducible), or a modelled
profile of per-call costs (deterministic). The modelled figures and where they come from:

- ``laptop``: this machine (2-core x86 VM): YOLO 4.1 ms (torch, one thread) on the 400 x 300 frame
  and 0.8 ms on the pipeline's 96 px re-detection region, KCF detect + update 0.44 ms, the checks
  0.02 ms (``benchmarks/detector_speed.py``, ``benchmarks/kcf_speed.py``; how they were measured:
  ``docs/concepts/perception.md``).
- ``orin_nano`` (Jetson Orin Nano class, CPU inference): the laptop figures x 3. Assumption, not
  a measurement: a Cortex-A78AE core at 1.5 GHz against this x86 core at 2-3x slower on scalar and
  SIMD-bound code (vendor single-thread benchmark ratios); the GPU is not used.
- ``rpi5`` (Raspberry Pi 5 class, Cortex-A76 at 2.4 GHz): the laptop figures x 4, same caveat.
- ``slow_detector``: YOLO at 200 ms (5 FPS) with laptop KCF: the paper's "5 vs 20 FPS" argument
  made concrete, a detector-bound embedded board; a region call costs what it does on the laptop
  relative to a frame (0.8 / 4.1).
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass
from typing import Any

from controllers.typed_config import ConfigError


@dataclass(frozen=True)
class HardwareProfile:
    """Seconds per call; ``measured`` uses the wall time of each call instead."""

    name: str
    yolo_s: float = 0.0
    yolo_region_s: float = 0.0
    kcf_s: float = 0.0
    check_s: float = 0.0
    measured: bool = False

    def __post_init__(self) -> None:
        for key in ("yolo_s", "yolo_region_s", "kcf_s", "check_s"):
            if not getattr(self, key) >= 0:
                raise ConfigError(f"hardware.{key}={getattr(self, key)} is invalid: allowed >= 0 seconds")

    @property
    def bypass(self) -> bool:
        """``none``: perception outside the compute model altogether (no bookkeeping)."""
        return self.name == "none"

    def cost(self, calls: tuple[int, int, int], wall_s: float) -> float:
        """The cost of one frame's perception: its (whole-frame detector, region detector, filter)
        calls at this profile's prices."""
        if self.measured:
            return wall_s
        frame, region, kcf = calls
        return frame * self.yolo_s + region * self.yolo_region_s + kcf * (self.kcf_s + self.check_s)


_LAPTOP = (4.1e-3, 0.8e-3, 0.44e-3, 0.02e-3)


def _laptop_times(factor: float) -> tuple[float, float, float, float]:
    yolo, region, kcf, check = _LAPTOP
    return factor * yolo, factor * region, factor * kcf, factor * check


PROFILES: dict[str, HardwareProfile] = {
    "none": HardwareProfile("none"),
    "measured": HardwareProfile("measured", measured=True),
    "laptop": HardwareProfile("laptop", *_LAPTOP),
    "orin_nano": HardwareProfile("orin_nano", *_laptop_times(3)),
    "rpi5": HardwareProfile("rpi5", *_laptop_times(4)),
    "slow_detector": HardwareProfile("slow_detector", 0.2, 0.2 * _LAPTOP[1] / _LAPTOP[0], *_LAPTOP[2:]),
}


def profile(name: str) -> HardwareProfile:
    if name not in PROFILES:
        raise ConfigError(f"hardware={name!r} is invalid: allowed {', '.join(PROFILES)}")
    return PROFILES[name]


@dataclass(frozen=True)
class Result:
    frame_time: float
    ready_time: float
    payload: Any


class ComputeModel:
    """The busy/drop/deliver bookkeeping, independent of what perception computes."""

    def __init__(self, hardware: HardwareProfile) -> None:
        self.hardware = hardware
        self.reset()

    def reset(self) -> None:
        self.busy_until = float("-inf")
        self._pending: deque[Result] = deque()
        self.current: Result | None = None
        self.processed = 0
        self.dropped = 0

    def accepts(self, t: float) -> bool:
        """Whether a frame taken at ``t`` is processed (else dropped: perception is busy)."""
        free = t >= self.busy_until - 1e-9
        if not free:
            self.dropped += 1
        return free

    def submit(self, t: float, cost: float, payload: Any) -> None:
        if cost < 0:
            raise ValueError(f"perception cost {cost} is invalid: allowed >= 0")
        self.processed += 1
        self.busy_until = t + cost
        self._pending.append(Result(t, t + cost, payload))

    def latest(self, t: float) -> Result | None:
        """The newest result available at ``t`` (never one whose cost has not elapsed)."""
        while self._pending and self._pending[0].ready_time <= t + 1e-9:
            self.current = self._pending.popleft()
        return self.current
