"""The types every controller speaks: measurements in, velocity commands out, shared limits.

These run on a real drone too, so nothing here knows about the simulator.
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from dataclasses import dataclass
from pathlib import Path
from typing import Any, ClassVar, Generic, TypeVar

import numpy as np

from controllers.typed_config import ConfigError, check_floats
from perception.box import BoundingBox
from perception.camera_model import CameraIntrinsics


@dataclass(frozen=True, slots=True)
class VelocityCommand:
    """Velocity set-point in the chaser's yaw-aligned level frame (FLU), m/s; yaw_rate rad/s, + left."""

    vx: float = 0.0
    vy: float = 0.0
    vz: float = 0.0
    yaw_rate: float = 0.0

    def as_array(self) -> np.ndarray:
        return np.array([self.vx, self.vy, self.vz, self.yaw_rate], dtype=np.float64)

    @classmethod
    def from_array(cls, values: np.ndarray | list[float] | tuple[float, ...]) -> VelocityCommand:
        a = np.asarray(values, dtype=np.float64).reshape(-1)
        if a.shape != (4,):
            raise ValueError(f"a velocity command has 4 values (vx, vy, vz, yaw_rate), got {a.shape[0]}")
        return cls(float(a[0]), float(a[1]), float(a[2]), float(a[3]))

    def is_finite(self) -> bool:
        return all(math.isfinite(x) for x in (self.vx, self.vy, self.vz, self.yaw_rate))


@dataclass(frozen=True, slots=True)
class Limits:
    """Per-axis command limits, enforced by the environment on every controller alike.

    Defaults are the project's starting point: 3 m/s per axis, 60 deg/s yaw rate. Degrees only here,
    at the config edge; ``yaw_rate`` gives rad/s.
    """

    vx: float = 3.0
    vy: float = 3.0
    vz: float = 3.0
    yaw_rate_deg: float = 60.0

    def __post_init__(self) -> None:
        check_floats(self)
        for name in ("vx", "vy", "vz", "yaw_rate_deg"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0):
                raise ConfigError(f"limits.{name}={value} is invalid: allowed a finite value > 0")

    @property
    def yaw_rate(self) -> float:
        return math.radians(self.yaw_rate_deg)

    def as_array(self) -> np.ndarray:
        return np.array([self.vx, self.vy, self.vz, self.yaw_rate], dtype=np.float64)

    def clip(self, cmd: VelocityCommand) -> VelocityCommand:
        """Saturate each axis independently (NaN is not handled here: check ``is_finite`` first)."""
        return VelocityCommand(
            min(max(cmd.vx, -self.vx), self.vx),
            min(max(cmd.vy, -self.vy), self.vy),
            min(max(cmd.vz, -self.vz), self.vz),
            min(max(cmd.yaw_rate, -self.yaw_rate), self.yaw_rate),
        )


@dataclass(frozen=True, slots=True)
class Measurement:
    """What a controller sees at one control step.

    ``box`` is None when there is no valid detection (confidence below the threshold).
    ``range`` is the measured distance to the target (m) or None. ``velocity`` is the chaser's
    own velocity in its level frame (odometry) and ``yaw`` its heading (rad, world).
    ``age`` is how old the perception result is (s): 0 unless a compute model delays it.
    ``roll`` and ``pitch`` are the chaser's attitude (rad, ZYX with ``yaw``) from its IMU: the camera
    is body-fixed, so a controller that reasons in 3-D needs them to place a pixel in the world.
    """

    t: float
    box: BoundingBox | None
    confidence: float
    source: str
    range: float | None
    velocity: tuple[float, float, float]
    yaw: float
    intrinsics: CameraIntrinsics
    age: float = 0.0
    roll: float = 0.0
    pitch: float = 0.0


@dataclass(frozen=True, slots=True)
class ControllerContext:
    """Fixed facts of an episode a controller may plan with."""

    dt: float
    intrinsics: CameraIntrinsics
    desired_distance: float
    limits: Limits
    seed: int = 0


ConfigT = TypeVar("ConfigT")


class Controller(ABC, Generic[ConfigT]):
    """The common controller interface: ``reset`` once per episode, then ``act`` every ``dt``.

    Subclasses set ``name`` and a dataclass ``Config`` with defaults (``controllers.make`` builds
    it from overrides); ``Controller[MyConfig]`` types ``self.config`` as ``MyConfig``. ``act``
    must return a finite command; the environment clips it to ``Limits`` either way, so the
    limits are the same for every controller.
    """

    name: ClassVar[str] = "controller"
    Config: ClassVar[type | None] = None
    context: ControllerContext  # set by reset(), before any act()
    config: ConfigT

    def __init__(self, config: Any = None) -> None:
        if config is None and self.Config is not None:
            config = self.Config()
        self.config = config

    def reset(self, context: ControllerContext) -> None:
        self.context = context

    @abstractmethod
    def act(self, measurement: Measurement) -> VelocityCommand:
        """The command for this step, from the newest measurement."""

    def stats(self) -> dict[str, float]:
        """Controller-specific counters for the episode log (solver failures, ...)."""
        return {}

    def files(self) -> tuple[Path, ...]:
        """Files outside the code that this controller's behaviour depends on (a policy, its card):
        studies fingerprint them by content, so a changed file is never mixed into old results."""
        return ()
