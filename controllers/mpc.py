"""A CasADi model-predictive controller on the EKF's target estimate.

Horizon: 15 steps of 0.1 s. The issue's starting point was 20; at 20 the act() median sat at its
2 ms budget on this machine (1.9-2.2 ms over six runs), at 15 it is 1.5 ms, and 1.5 s still
spans the chaser's 0.32 s velocity lag almost five times.

Model over the horizon (``horizon`` steps of ``step`` s): the target's position relative to the
chaser ``p`` (world axes) moves with the EKF's target velocity, held constant, minus the chaser's
velocity ``v``; ``v`` follows the level-frame command rotated by the heading through a first-order
lag ``tau_velocity``; the heading integrates the yaw-rate command (its lag, 0.05 s, is shorter than
a step and is left out). ``tau_velocity = 0.32 s`` is the simulated autopilot's: its 2 m/s step
reaches 90 % in 0.73 s, and 0.73 / ln 10 = 0.32 (``sim/quadrotor.py``).

Cost: range to d*, horizontal bearing and elevation of the target off the optical axis (as sines),
command effort and command rate (in units of the limits). A soft field-of-view constraint keeps
bearing and elevation inside 80 % of the half-angles (slack penalised); the commands are bounded
hard by ``Limits``.

Solver: fatrop on the stage-wise problem (variables declared x0, u0, x1, u1, ... and each stage's
dynamics before its path constraints, as fatrop's structure detection needs), ipopt as the
fallback option. Each solve is warm-started from the previous plan shifted by one step. When the
solver fails (no convergence within ``max_iter`` iterations, a deterministic limit), the controller
applies the next command of the previous plan (shifted) and counts it in ``stats()``.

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
from typing import Any, Literal

import casadi as ca
import numpy as np

from controllers.base import Controller, ControllerContext, Measurement, VelocityCommand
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
        if not 0 < self.fov_margin <= 1:
            raise ConfigError(f"mpc.fov_margin={self.fov_margin} is invalid: allowed (0, 1]")


class SolverFailureError(RuntimeError):
    """The NLP solver returned without a usable solution."""


class _Problem:
    """The stage-wise NLP, built once per episode context; ``solve`` returns the plan."""

    def __init__(self, c: MpcConfig, ctx: ControllerContext) -> None:
        self.c = c
        lim = ctx.limits.as_array()
        self.lim = lim
        opti = ca.Opti()
        n = c.horizon
        # state: relative target position (3), chaser velocity (3), heading, previous command (4);
        # carrying the previous command in the state keeps the rate cost within a stage (fatrop
        # needs every cost and constraint to couple stage k's state and controls only)
        self.p_x0 = opti.parameter(11)
        self.p_vt = opti.parameter(3)
        xs, us, ss = [], [], []
        for k in range(n + 1):  # fatrop: x_k, then u_k, then the slack of stage k
            xs.append(opti.variable(11))
            if k < n:
                us.append(opti.variable(4))
                ss.append(opti.variable(1))
        a = math.exp(-c.step / c.tau_velocity)
        sin_h = math.sin(c.fov_margin * ctx.intrinsics.hfov / 2) ** 2
        sin_v = math.sin(c.fov_margin * ctx.intrinsics.vfov / 2) ** 2
        def view_terms(x):
            p = x[0:3]
            dist = ca.sqrt(ca.sumsqr(p) + 1e-6)
            bearing = (-ca.sin(x[6]) * p[0] + ca.cos(x[6]) * p[1]) / dist
            return dist, bearing, p[2] / dist

        def state_cost(x):
            dist, bearing, elevation = view_terms(x)
            return (c.w_range * (dist - ctx.desired_distance) ** 2 + c.w_bearing * bearing**2
                    + c.w_elevation * elevation**2)

        cost: Any = 0  # becomes a CasADi expression with the first term
        for k in range(n):
            x, u, s, nxt = xs[k], us[k], ss[k], xs[k + 1]
            cpsi, spsi = ca.cos(x[6]), ca.sin(x[6])
            v_cmd = ca.vertcat(cpsi * u[0] - spsi * u[1], spsi * u[0] + cpsi * u[1], u[2])
            # stage k: its dynamics first, then its path constraints (fatrop's structure detection)
            opti.subject_to(nxt[0:3] == x[0:3] + c.step * (self.p_vt - x[3:6]))
            opti.subject_to(nxt[3:6] == a * x[3:6] + (1 - a) * v_cmd)
            opti.subject_to(nxt[6] == x[6] + c.step * u[3])
            opti.subject_to(nxt[7:11] == u)
            if k == 0:
                opti.subject_to(x == self.p_x0)
            opti.subject_to(opti.bounded(-lim, u, lim))
            opti.subject_to(s >= 0)
            if k > 0:  # x0 is given; the soft field of view constrains the predicted states
                _, bearing, elevation = view_terms(x)
                opti.subject_to(bearing**2 <= sin_h + s)
                opti.subject_to(elevation**2 <= sin_v + s)
                cost += state_cost(x)
            cost += (c.w_effort * ca.sumsqr(u / lim) + c.w_rate * ca.sumsqr((u - x[7:11]) / lim) + c.w_slack * s)
        cost += state_cost(xs[n])
        opti.minimize(cost)
        if c.solver == "fatrop":
            inner = {"print_level": 0, "max_iter": c.max_iter, "tol": c.tolerance, "mu_init": c.mu_init}
            opti.solver("fatrop", {"structure_detection": "auto", "expand": True, "print_time": False,
                                   "debug": False, "fatrop": inner})
        else:
            opti.solver("ipopt", {"expand": True, "print_time": False},
                        {"print_level": 0, "max_iter": c.max_iter, "sb": "yes", "tol": c.tolerance,
                         "mu_init": c.mu_init, "warm_start_init_point": "yes"})
        self.opti, self.xs, self.us, self.ss = opti, xs, us, ss
        x_all, u_all = ca.horzcat(*xs), ca.horzcat(*us)
        # one CasADi Function (parameters and initial guesses in, plan out): calling it skips
        # Opti's per-variable bookkeeping, which cost more than the solver's own iterations
        self._fn = opti.to_function("mpc", [self.p_x0, self.p_vt, x_all, u_all], [x_all, u_all],
                                    ["x0", "vt", "x_guess", "u_guess"], ["x", "u"])
        self._warm: tuple[np.ndarray, np.ndarray] | None = None

    def solve(self, x0: np.ndarray, v_target: np.ndarray) -> np.ndarray:
        """(horizon, 4) commands from ``x0`` (state and previous command); raises SolverFailureError."""
        n = self.c.horizon
        if self._warm is None:
            x_guess, u_guess = np.tile(x0[:, None], (1, n + 1)), np.zeros((4, n))
        else:  # the previous plan, shifted by one step
            xw, uw = self._warm
            x_guess = np.hstack((xw[:, 1:], xw[:, -1:]))
            u_guess = np.hstack((uw[:, 1:], uw[:, -1:]))
        try:
            x_sol, u_sol = self._fn(x0, v_target, x_guess, u_guess)
        except RuntimeError as exc:
            self._warm = None
            raise SolverFailureError(str(exc).splitlines()[-1][:200]) from exc
        stats = self._fn.stats()
        if not stats.get("success", False):
            self._warm = None
            raise SolverFailureError(str(stats.get("return_status", "solver did not converge")))
        x_sol, u_sol = np.asarray(x_sol), np.asarray(u_sol)
        self._warm = (x_sol, u_sol)
        return np.clip(u_sol.T, -self.lim, self.lim)


class Mpc(Controller[MpcConfig]):
    name = "mpc"
    Config = MpcConfig

    def reset(self, context: ControllerContext) -> None:
        super().reset(context)
        self.estimator = TargetEstimator(context.intrinsics, context.dt, self.config.estimator)
        if getattr(self, "_problem_key", None) != (context.dt, context.limits, context.desired_distance,
                                                   context.intrinsics):
            self.problem = _Problem(self.config, context)
            self._problem_key = (context.dt, context.limits, context.desired_distance, context.intrinsics)
        self.problem._warm = None
        self._plan: np.ndarray | None = None
        self._plan_index = 0
        self._u_prev = np.zeros(4)
        self._side = 0.0
        self.counters = {"solves": 0, "failures": 0, "over_budget": 0, "fallbacks": 0}
        self._solve_ms_max = 0.0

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
