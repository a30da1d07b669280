"""The environment's typed configuration, with the paper's scenario defaults."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from controllers.base import Limits
from controllers.observation import ObservationConfig
from controllers.typed_config import ConfigError, check_floats
from perception.detector import DETECTION_THRESHOLD
from perception.pipeline import PipelineConfig
from perception.plugins import UnknownPluginError
from perception.registry import tracker_class
from sim.camera import CameraConfig
from sim.compute import profile as compute_profile
from sim.frontends import FRONT_ENDS, DetectorConfig
from sim.reward import RewardConfig
from sim.scenarios import distribution
from sim.scenery import SceneryConfig
from sim.sensing import DetectorErrorModel
from sim.wind import WindConfig


@dataclass(frozen=True)
class ScenarioConfig:
    """Start, maneuver distribution, timing and termination, as in the paper.

    ``range_noise``: the measured distance is the true one times (1 + N(0, range_noise)), from a
    rangefinder along the detected box's centre ray: available only when a valid box's centre lies
    on the target (a false or drifted box gets no range), standing in for the paper's distance input.
    """

    distribution: str = "nominal"
    altitude: float = 50.0
    target_ahead: float = 8.0
    desired_distance: float = 8.0
    max_steps: int = 1000
    lost_steps: int = 25
    dt: float = 0.1
    physics_hz: float = 240.0
    range_noise: float = 0.02
    limits: Limits = field(default_factory=Limits)

    def __post_init__(self) -> None:
        check_floats(self)
        distribution(self.distribution)
        if not (math.isfinite(self.dt) and self.dt > 0):
            raise ConfigError(f"scenario.dt={self.dt} is invalid: allowed a finite value > 0")
        if not self.physics_hz > 0:
            raise ConfigError(f"scenario.physics_hz={self.physics_hz} is invalid: allowed > 0")
        n = self.dt * self.physics_hz
        if abs(n - round(n)) > 1e-6 or round(n) < 1:
            raise ConfigError(f"scenario.dt={self.dt} is not a whole number of physics steps at "
                             f"{self.physics_hz} Hz: allowed multiples of {1 / self.physics_hz:.6g} s")
        if self.max_steps < 1:
            raise ConfigError(f"scenario.max_steps={self.max_steps} is invalid: allowed >= 1")
        if self.lost_steps < 1:
            raise ConfigError(f"scenario.lost_steps={self.lost_steps} is invalid: allowed >= 1")
        if not self.altitude > 1.0:
            raise ConfigError(f"scenario.altitude={self.altitude} is invalid: allowed > 1 m")
        if not self.target_ahead > 0.5:
            raise ConfigError(f"scenario.target_ahead={self.target_ahead} is invalid: allowed > 0.5 m")
        if not self.desired_distance > 0:
            raise ConfigError(f"scenario.desired_distance={self.desired_distance} is invalid: allowed > 0")
        if self.range_noise < 0:
            raise ConfigError(f"scenario.range_noise={self.range_noise} is invalid: allowed >= 0")

    @property
    def substeps(self) -> int:
        return round(self.dt * self.physics_hz)


@dataclass(frozen=True)
class EnvConfig:
    """Everything an episode depends on. ``perception`` picks the front-end (``sim.frontends``):
    ``projected`` (no rendering, the default for training and sweeps) or a tracker on rendered
    frames: ``yolo``, ``kcf``, ``yolo_kcf`` (the paper's system)."""

    scenario: ScenarioConfig = field(default_factory=ScenarioConfig)
    camera: CameraConfig = field(default_factory=CameraConfig)
    wind: WindConfig = field(default_factory=WindConfig)
    scenery: SceneryConfig = field(default_factory=SceneryConfig)
    sensing: DetectorErrorModel = field(default_factory=DetectorErrorModel)
    reward: RewardConfig = field(default_factory=RewardConfig)
    observation: ObservationConfig = field(default_factory=ObservationConfig)
    perception: str = "projected"
    detector: DetectorConfig = field(default_factory=DetectorConfig)
    pipeline: PipelineConfig = field(default_factory=PipelineConfig)
    airframe: str = "x450"
    hardware: str = "none"  # perception compute profile (sim.compute): none = no latency, as the paper

    def __post_init__(self) -> None:
        check_floats(self)
        compute_profile(self.hardware)
        if self.perception not in FRONT_ENDS:
            try:
                tracker_class(self.perception)
            except UnknownPluginError as exc:
                raise ConfigError(f"perception={self.perception!r} is invalid: allowed {', '.join(FRONT_ENDS)}, "
                                 f"or a tracker plugin ({exc})") from None
        if self.pipeline.threshold != DETECTION_THRESHOLD:  # the front-end takes detector.threshold
            raise ConfigError(f"pipeline.threshold={self.pipeline.threshold} is not used in the env: set "
                             f"detector.threshold instead (the one threshold every rendered front-end applies)")
