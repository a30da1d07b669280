"""``oracle``: the privileged reference, the MPC with perfect information.

Registered under the ``chasebench.controllers`` entry-point group (pyproject.toml), as a plug-in
is: it sees the truth, so it lives above the controller interface, not among the controllers.

It plans with the MPC's model, cost and real-time iteration (its ``mpc`` config) but on the truth:
the target's true position relative to the camera instead of the EKF's estimate, and the target's
velocity over the horizon predicted from the commands its maneuver will give it, through the same
autopilot lag as the chaser's (both drones fly one airframe and autopilot). A target that reacts to
the chaser has no known future commands: its current velocity is held over the horizon.

An episode the oracle keeps to the end is *feasible*: a chaser with these limits could keep it.
The label is a lower bound on what is possible, not a proof of impossibility: the oracle is strong,
not optimal (a finite horizon, one Gauss-Newton step per control step, and for a reactive target
a constant-velocity prediction), so an episode it loses may still be winnable.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from controllers.base import ControllerContext, Measurement, VelocityCommand
from controllers.mpc import MpcConfig
from controllers.mpc_model import Model, SolverFailureError, Weights
from controllers.mpc_rti import RtiProblem
from controllers.registry import REFERENCE
from controllers.typed_config import check_floats
from sim.privileged import PrivilegedController, PrivilegedState


@dataclass(frozen=True)
class OracleConfig:
    mpc: MpcConfig = field(default_factory=MpcConfig)  # the model, cost and iteration counts it plans with

    def __post_init__(self) -> None:
        check_floats(self)


class Oracle(PrivilegedController[OracleConfig]):
    name = REFERENCE
    Config = OracleConfig

    def reset(self, context: ControllerContext) -> None:
        super().reset(context)
        c = self.config.mpc
        weights = Weights(c.w_range, c.w_bearing, c.w_elevation, c.w_effort, c.w_rate, c.w_slack, c.fov_margin)
        key = (context.dt, context.limits, context.desired_distance, context.intrinsics)
        if getattr(self, "_problem_key", None) != key:
            model = Model.of(c.horizon, c.step, c.tau_velocity, weights, context)
            self.problem = RtiProblem(model, c.cold_iterations, stage_velocities=True)
            self._problem_key = key
        self.problem.forget()
        self._state: PrivilegedState | None = None
        self._u_prev = np.zeros(4)
        self.counters = {"solves": 0, "failures": 0}

    @property
    def lookahead(self) -> int:
        return self.config.mpc.horizon

    def observe(self, state: PrivilegedState) -> None:
        self._state = state

    def stats(self) -> dict[str, float]:
        return {f"oracle_{k}": float(v) for k, v in self.counters.items()}

    def applied(self, command: VelocityCommand) -> None:
        """The command the chaser flew this step when the reference did not fly it (DAgger's student
        did): the next plan starts from it, as the command-rate cost needs."""
        self._u_prev = command.as_array()

    def target_velocities(self, state: PrivilegedState) -> np.ndarray:
        """(3, horizon): the target's velocity at each stage, from its commands through the autopilot
        lag, or its current velocity held."""
        c = self.config.mpc
        v = np.asarray(state.target_velocity, dtype=np.float64)
        if state.target_commands is None:
            return np.tile(v[:, None], (1, c.horizon))
        a = math.exp(-c.step / c.tau_velocity)
        out = np.empty((3, c.horizon))
        for k in range(c.horizon):  # stage k's velocity moves p from stage k to k + 1
            out[:, k] = v
            v = a * v + (1 - a) * np.asarray(state.target_commands[k], dtype=np.float64)
        return out

    def act(self, m: Measurement) -> VelocityCommand:
        s = self._state
        if s is None:
            raise RuntimeError("the oracle acts on the truth: observe() must come before act()")
        cy, sy = math.cos(m.yaw), math.sin(m.yaw)
        vl = m.velocity
        v_chaser = np.array([cy * vl[0] - sy * vl[1], sy * vl[0] + cy * vl[1], vl[2]])
        p = np.asarray(s.target_position, dtype=np.float64) - np.asarray(s.camera_position, dtype=np.float64)
        x0 = np.concatenate((p, v_chaser, [m.yaw], self._u_prev))
        try:
            plan = self.problem.solve(x0, self.target_velocities(s))
        except SolverFailureError:
            self.counters["failures"] += 1
            self._u_prev = np.zeros(4)
            return VelocityCommand()
        self.counters["solves"] += 1
        self._u_prev = plan[0]
        return VelocityCommand.from_array(plan[0])
