"""A CasADi model-predictive controller on the EKF's target estimate.

Horizon: 15 steps of 0.1 s, which spans the chaser's 0.32 s velocity lag almost five times. The
model and cost are in ``controllers/mpc_model.py``: range to d*, the target's bearing and elevation
off the optical axis, command effort and rate, a soft field of view (slack penalised) and hard
command limits. ``tau_velocity = 0.32 s`` is the simulated autopilot's: its 2 m/s step reaches
90 % in 0.73 s, and 0.73 / ln 10 = 0.32 (``sim/quadrotor.py``).

Two schemes solve it (``scheme``):

- ``rti`` (default, ``controllers/mpc_rti.py``): the real-time iteration, one Gauss-Newton QP per
  control step from the previous plan shifted by a step;
- ``nlp`` (``controllers/mpc_nlp.py``): the NLP solved to convergence each step by fatrop (or
  ipopt), within ``max_iter`` iterations.

When a solve fails, the controller applies the next command of the previous plan (shifted) and
counts it in ``stats()``.

Wall time never changes a result by default: each solve's wall time is measured (the slowest is
``mpc_solve_ms_max`` in ``stats()``), and ``budget_ms`` acts only with ``realtime = True``, the
mode for a real vehicle or a hardware-in-the-loop run, where a solve slower than the budget is
discarded as it would be on board. That mode depends on the machine and its load: it is not
reproducible.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import Literal

import numpy as np

from controllers.base import Controller, ControllerContext, Measurement, VelocityCommand
from controllers.mpc_model import Model, SolverFailureError, Weights
from controllers.mpc_nlp import NlpProblem
from controllers.mpc_rti import RtiProblem
from controllers.typed_config import ConfigError, check_floats
from perception.estimator import EstimatorConfig, TargetEstimator


@dataclass(frozen=True)
class MpcConfig:
    horizon: int = 15
    step: float = 0.1
    tau_velocity: float = 0.32
    w_range: float = 1.0
    w_bearing: float = 20.0
    w_elevation: float = 20.0
    w_effort: float = 0.05
    w_rate: float = 0.5
    w_slack: float = 1000.0
    fov_margin: float = 0.8
    scheme: Literal["rti", "nlp"] = "rti"
    cold_iterations: int = 3
    solver: Literal["fatrop", "ipopt"] = "fatrop"
    max_iter: int = 30
    tolerance: float = 1e-3
    mu_init: float = 1e-3
    budget_ms: float = 50.0
    realtime: bool = False
    search_yaw_fraction: float = 0.5
    estimator: EstimatorConfig = field(default_factory=EstimatorConfig)

    def __post_init__(self) -> None:
        check_floats(self)
        if self.horizon < 2:
            raise ConfigError(f"mpc.horizon={self.horizon} is invalid: allowed >= 2")
        for name in ("step", "tau_velocity", "budget_ms"):
            if not getattr(self, name) > 0:
                raise ConfigError(f"mpc.{name}={getattr(self, name)} is invalid: allowed > 0")
        if self.cold_iterations < 1:
            raise ConfigError(f"mpc.cold_iterations={self.cold_iterations} is invalid: allowed >= 1")
        if not 0 < self.fov_margin <= 1:
            raise ConfigError(f"mpc.fov_margin={self.fov_margin} is invalid: allowed (0, 1]")


class Mpc(Controller[MpcConfig]):
    name = "mpc"
    Config = MpcConfig

    def reset(self, context: ControllerContext) -> None:
        super().reset(context)
        self.estimator = TargetEstimator(context.intrinsics, context.dt, self.config.estimator)
        key = (context.dt, context.limits, context.desired_distance, context.intrinsics)
        if getattr(self, "_problem_key", None) != key:
            self.problem = self._build(context)
            self._problem_key = key
        self.problem.forget()
        self._plan: np.ndarray | None = None
        self._plan_index = 0
        self._u_prev = np.zeros(4)
        self._side = 0.0
        self.counters = {"solves": 0, "failures": 0, "over_budget": 0, "fallbacks": 0}
        self._solve_ms_max = 0.0

    def _build(self, context: ControllerContext) -> RtiProblem | NlpProblem:
        c = self.config
        weights = Weights(c.w_range, c.w_bearing, c.w_elevation, c.w_effort, c.w_rate, c.w_slack, c.fov_margin)
        model = Model.of(c.horizon, c.step, c.tau_velocity, weights, context)
        if c.scheme == "rti":
            return RtiProblem(model, c.cold_iterations)
        return NlpProblem(model, c.solver, c.max_iter, c.tolerance, c.mu_init)

    def stats(self) -> dict[str, float]:
        """Counters (``over_budget`` only counts in ``realtime`` mode) and the slowest solve's wall time."""
        return {f"mpc_{k}": float(v) for k, v in self.counters.items()} | {
            "mpc_solve_ms_max": self._solve_ms_max} | {
            f"ekf_{k}": float(v) for k, v in self.estimator.stats.items()}

    def _fallback(self) -> VelocityCommand:
        self.counters["fallbacks"] += 1
        if self._plan is not None and self._plan_index + 1 < len(self._plan):
            self._plan_index += 1
            u = self._plan[self._plan_index]
        else:
            u = np.zeros(4)
        self._u_prev = u
        return VelocityCommand.from_array(u)

    def act(self, m: Measurement) -> VelocityCommand:
        c, ctx = self.config, self.context
        cy, sy = math.cos(m.yaw), math.sin(m.yaw)
        vl = m.velocity
        v_chaser = np.array([cy * vl[0] - sy * vl[1], sy * vl[0] + cy * vl[1], vl[2]])
        est = self.estimator
        est.step_from_odometry(m.box, m.range, vl, m.yaw, m.pitch, m.roll, m.age)
        if not est.ready:
            self._plan = None
            if c.scheme == "rti":  # one step per control step: a stale plan is a poor point to start from
                self.problem.forget()
            return VelocityCommand(yaw_rate=self._side * c.search_yaw_fraction * ctx.limits.yaw_rate)
        p = est.position
        self._side = 1.0 if -sy * p[0] + cy * p[1] > 0 else -1.0
        x0 = np.concatenate((p, v_chaser, [m.yaw], self._u_prev))
        t0 = time.perf_counter()
        try:
            plan = self.problem.solve(x0, est.velocity)
        except SolverFailureError:
            self.counters["failures"] += 1
            return self._fallback()
        self.counters["solves"] += 1
        solve_ms = (time.perf_counter() - t0) * 1e3
        self._solve_ms_max = max(self._solve_ms_max, solve_ms)
        if c.realtime and solve_ms > c.budget_ms:
            self.counters["over_budget"] += 1
            return self._fallback()
        self._plan, self._plan_index = plan, 0
        self._u_prev = plan[0]
        return VelocityCommand.from_array(plan[0])
