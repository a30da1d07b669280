"""The MPC's prediction model and cost terms, shared by its two solution schemes.

State ``x`` (11): the target's position relative to the chaser ``p`` (world axes, 3), the chaser's
velocity ``v`` (3), its heading, and the previous command (4). Carrying the previous command in the
state keeps the rate cost within a stage. Command ``u`` (4): level-frame velocity and yaw rate.

``p`` moves with the EKF's target velocity, held constant, minus ``v``; ``v`` follows the command
rotated by the heading through a first-order lag ``tau_velocity``; the heading integrates the
yaw-rate command (its lag, 0.05 s, is shorter than a step and is left out).

The cost is a sum of squares (``residuals``) plus the field-of-view slack's linear penalty, so a
Gauss-Newton Hessian of it is exact for every term that is linear in the variables.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import casadi as ca
import numpy as np

from controllers.base import ControllerContext

N_STATE = 11
N_COMMAND = 4


class SolverFailureError(RuntimeError):
    """The solver returned without a usable solution."""


@dataclass(frozen=True)
class Weights:
    """The cost's weights and the soft field of view, read from the MPC's config."""

    w_range: float
    w_bearing: float
    w_elevation: float
    w_effort: float
    w_rate: float
    w_slack: float
    fov_margin: float


@dataclass(frozen=True)
class Model:
    """The discrete-time model and cost of one episode context."""

    horizon: int
    step: float
    tau_velocity: float
    weights: Weights
    limits: np.ndarray
    desired_distance: float
    sin2_half_hfov: float
    sin2_half_vfov: float

    @classmethod
    def of(cls, horizon: int, step: float, tau_velocity: float, weights: Weights,
           ctx: ControllerContext) -> Model:
        """The model for ``ctx``: its limits, d* and the camera's field of view (shrunk by the margin)."""
        margin = weights.fov_margin
        return cls(horizon, step, tau_velocity, weights, ctx.limits.as_array(), ctx.desired_distance,
                   math.sin(margin * ctx.intrinsics.hfov / 2) ** 2, math.sin(margin * ctx.intrinsics.vfov / 2) ** 2)

    def next_state(self, x: Any, u: Any, v_target: Any) -> Any:
        """One step of the prediction model (CasADi expressions in, expression out)."""
        a = math.exp(-self.step / self.tau_velocity)
        cpsi, spsi = ca.cos(x[6]), ca.sin(x[6])
        v_cmd = ca.vertcat(cpsi * u[0] - spsi * u[1], spsi * u[0] + cpsi * u[1], u[2])
        return ca.vertcat(x[0:3] + self.step * (v_target - x[3:6]), a * x[3:6] + (1 - a) * v_cmd,
                          x[6] + self.step * u[3], u)

    @staticmethod
    def view(x: Any) -> tuple[Any, Any, Any]:
        """Range, and the sines of the target's bearing and elevation off the optical axis."""
        p = x[0:3]
        dist = ca.sqrt(ca.sumsqr(p) + 1e-6)
        return dist, (-ca.sin(x[6]) * p[0] + ca.cos(x[6]) * p[1]) / dist, p[2] / dist

    def view_residuals(self, x: Any) -> Any:
        """The state cost's square roots: range to d*, bearing, elevation."""
        w = self.weights
        dist, bearing, elevation = self.view(x)
        return ca.vertcat(math.sqrt(w.w_range) * (dist - self.desired_distance),
                          math.sqrt(w.w_bearing) * bearing, math.sqrt(w.w_elevation) * elevation)

    def command_residuals(self, x: Any, u: Any) -> Any:
        """Effort and rate (in units of the limits): linear in the command and the previous one."""
        w = self.weights
        return ca.vertcat(math.sqrt(w.w_effort) * u / self.limits,
                          math.sqrt(w.w_rate) * (u - x[7:11]) / self.limits)

    def fov_constraints(self, x: Any, slack: Any) -> Any:
        """Soft field of view, as ``<= 0`` rows: bearing and elevation inside the shrunk half-angles."""
        _, bearing, elevation = self.view(x)
        return ca.vertcat(bearing**2 - self.sin2_half_hfov - slack, elevation**2 - self.sin2_half_vfov - slack)
