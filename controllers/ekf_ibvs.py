"""EKF-augmented IBVS: visual servoing on filtered features, with target-velocity feed-forward.

The features come from ``perception.estimator.TargetEstimator`` (the target's position and
velocity relative to the chaser), so they are smoothed, and predicted through missed detections
instead of frozen. The law is the moving-target IBVS ``e' = L v + de/dt`` solved for the chaser's
velocity in its level frame: each feature error is driven to zero at its gain, and the estimated
target velocity (the ``de/dt`` term) is fed forward so the chaser moves with the target instead of
reacting to where it was:

- yaw rate = ``k_psi`` x horizontal bearing + the line-of-sight rate of the relative motion
  (target minus chaser velocity: once the chaser moves with the target there is none to turn for);
- lateral and vertical speeds = the target's level-frame velocity + ``k_y``, ``k_z`` x offsets;
- forward speed = the target's forward velocity + ``k_x`` x (range - d*) x cos^2(elevation): the
  approach is damped while the target is far above or below, where closing in would steepen the
  elevation beyond the vertical field of view.

With no estimate (never seen, or lost: the EKF's position variance exceeded its cap) it turns
toward the side where the estimate was last and holds still otherwise. The camera is assumed on
the body axis without up-tilt (chasebench's default mount).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from controllers.base import Controller, ControllerContext, Measurement, VelocityCommand
from controllers.typed_config import ConfigError, check_floats
from perception.estimator import EstimatorConfig, TargetEstimator


@dataclass(frozen=True)
class EkfIbvsConfig:
    """Gains hand-set on the design point (A = 5, f = 0.1), not tuned by an optimiser."""

    k_psi: float = 1.5
    k_y: float = 0.8
    k_z: float = 1.5
    k_x: float = 0.8
    feedforward: float = 1.0
    search_yaw_fraction: float = 0.5
    estimator: EstimatorConfig = field(default_factory=EstimatorConfig)

    def __post_init__(self) -> None:
        check_floats(self)
        for name in ("k_psi", "k_y", "k_z", "k_x", "feedforward", "search_yaw_fraction"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value >= 0):
                raise ConfigError(f"ekf_ibvs.{name}={value} is invalid: allowed a finite value >= 0")


class EkfIbvs(Controller[EkfIbvsConfig]):
    name = "ekf_ibvs"
    Config = EkfIbvsConfig

    def reset(self, context: ControllerContext) -> None:
        super().reset(context)
        self.estimator = TargetEstimator(context.intrinsics, context.dt, self.config.estimator)
        self._side = 0.0

    def stats(self) -> dict[str, float]:
        return {f"ekf_{k}": float(v) for k, v in self.estimator.stats.items()}

    def act(self, m: Measurement) -> VelocityCommand:
        c, ctx = self.config, self.context
        cy, sy = math.cos(m.yaw), math.sin(m.yaw)
        vl = m.velocity
        est = self.estimator
        est.step_from_odometry(m.box, m.range, vl, m.yaw, m.pitch, m.roll, m.age)
        if not est.ready:
            return VelocityCommand(yaw_rate=self._side * c.search_yaw_fraction * ctx.limits.yaw_rate)
        p, v = est.position, est.velocity
        # level frame of the current heading
        px, py = cy * p[0] + sy * p[1], -sy * p[0] + cy * p[1]
        vx, vy = cy * v[0] + sy * v[1], -sy * v[0] + cy * v[1]
        pz, vz = p[2], v[2]
        horizontal = max(math.hypot(px, py), 1e-3)
        distance = math.hypot(horizontal, pz)
        bearing = math.atan2(py, px)
        self._side = 1.0 if bearing > 0 else -1.0
        rel_x, rel_y = vx - vl[0], vy - vl[1]  # relative velocity, level frame
        los_rate = (px * rel_y - py * rel_x) / horizontal**2
        cos_el = horizontal / distance
        ff = c.feedforward
        return ctx.limits.clip(VelocityCommand(
            vx=ff * vx + c.k_x * (distance - ctx.desired_distance) * cos_el**2,
            vy=ff * vy + c.k_y * py,
            vz=ff * vz + c.k_z * pz,
            yaw_rate=c.k_psi * bearing + ff * los_rate,
        ))
