"""The paper's IBVS baseline ("PID"), each image error mapped to the axis that corrects it.

Errors (the paper's IBVS law), in our frames: the horizontal bearing ``e_u = (u - c_x) / f_x`` drives
the yaw rate (turn toward the target) and the lateral speed (``e_u * d`` metres of offset); the
vertical bearing ``e_v = (v - c_y) / f_y`` drives the climb rate (``e_v * d`` metres); the range
error ``e_d = d - d*`` drives the forward speed. Each axis is a PID with anti-windup.
Range comes from the measurement, or, without one, from the box width and the target's width.

Lost target: the last command is held for ``hold_steps`` (short dropouts), then the chaser stops
moving horizontally, turns toward the side where the target was last seen at
``search_yaw_fraction`` of the yaw-rate limit, and climbs or descends toward where it was last
seen at ``search_climb_fraction`` of the vertical limit. Integrators are kept (not wound up
further) and derivatives restarted.

Default gains: tuned for A = 5 m/s, f = 0.1 Hz by ``studies/tune_pid.py`` (see its docstring
and the README for the command and the objective).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from controllers.base import Controller, ControllerContext, Measurement, VelocityCommand
from controllers.pid_terms import PidTerm
from controllers.typed_config import ConfigError, check_floats


@dataclass(frozen=True)
class PidConfig:
    """Gains: P and D from ``python studies/tune_pid.py --episodes 8 --max-steps 600 --evals 200
    --seed 1000`` (cost -0.525: 56 % of the design episodes' steps tracked), rounded to three
    significant figures; the small I gains and the rest are hand-set, not tuned."""

    k_psi: float = 1.29
    ki_psi: float = 0.1
    kd_psi: float = 0.0458
    k_y: float = 2.38
    ki_y: float = 0.05
    kd_y: float = 0.1
    k_z: float = 2.47
    ki_z: float = 0.05
    kd_z: float = 0.0623
    k_x: float = 0.820
    ki_x: float = 0.05
    kd_x: float = 0.0912
    derivative_tau: float = 0.2
    hold_steps: int = 3
    search_yaw_fraction: float = 0.5
    search_climb_fraction: float = 0.5
    target_width: float = 0.57

    def __post_init__(self) -> None:
        check_floats(self)
        for name, value in self.__dict__.items():
            if isinstance(value, float) and not (math.isfinite(value) and value >= 0):
                raise ConfigError(f"pid.{name}={value} is invalid: allowed a finite value >= 0")
        if self.hold_steps < 0:
            raise ConfigError(f"pid.hold_steps={self.hold_steps} is invalid: allowed >= 0")
        for name in ("search_yaw_fraction", "search_climb_fraction"):
            if not 0 <= getattr(self, name) <= 1:
                raise ConfigError(f"pid.{name}={getattr(self, name)} is invalid: allowed [0, 1]")
        if not self.target_width > 0:
            raise ConfigError(f"pid.target_width={self.target_width} is invalid: allowed > 0")


class IbvsPid(Controller[PidConfig]):
    name = "pid"
    Config = PidConfig

    def reset(self, context: ControllerContext) -> None:
        super().reset(context)
        c, lim = self.config, context.limits
        tau = c.derivative_tau
        self.yaw = PidTerm(c.k_psi, c.ki_psi, c.kd_psi, lim.yaw_rate, tau)
        self.lat = PidTerm(c.k_y, c.ki_y, c.kd_y, lim.vy, tau)
        self.vert = PidTerm(c.k_z, c.ki_z, c.kd_z, lim.vz, tau)
        self.fwd = PidTerm(c.k_x, c.ki_x, c.kd_x, lim.vx, tau)
        self._last = VelocityCommand()
        self._last_side = (0.0, 0.0)
        self._missed = 0

    def _range(self, m: Measurement) -> float:
        """The measured range, else the pinhole estimate from the box width (called with a box)."""
        if m.range is not None and m.range > 0:
            return m.range
        assert m.box is not None
        width = max(m.box.width, 1.0)
        return self.config.target_width * m.intrinsics.fx / width

    def act(self, m: Measurement) -> VelocityCommand:
        ctx = self.context
        if m.box is None:
            return self._lost(ctx)
        self._missed = 0
        k = m.intrinsics
        u, v = m.box.center
        e_u = (u - k.cx) / k.fx
        e_v = (v - k.cy) / k.fy
        d = self._range(m)
        dt = ctx.dt
        self._last_side = (-1.0 if e_u > 0 else 1.0, -1.0 if e_v > 0 else 1.0)
        cmd = VelocityCommand(
            vx=self.fwd.update(d - ctx.desired_distance, dt),
            vy=-self.lat.update(e_u * d, dt),
            vz=-self.vert.update(e_v * d, dt),
            yaw_rate=-self.yaw.update(e_u, dt),
        )
        self._last = cmd
        return cmd

    def _lost(self, ctx: ControllerContext) -> VelocityCommand:
        self._missed += 1
        for term in (self.yaw, self.lat, self.vert, self.fwd):
            term.freeze()
        if self._missed <= self.config.hold_steps:
            return self._last
        c, (turn, climb) = self.config, self._last_side
        return VelocityCommand(vz=climb * c.search_climb_fraction * ctx.limits.vz,
                               yaw_rate=turn * c.search_yaw_fraction * ctx.limits.yaw_rate)
