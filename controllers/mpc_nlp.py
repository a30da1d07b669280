"""The MPC's full solve: the stage-wise NLP to convergence with fatrop (or ipopt), each step.

Variables are declared x0, u0, x1, u1, ... and each stage's dynamics before its path constraints,
as fatrop's structure detection needs. Each solve is warm-started from the previous plan shifted by
one step; a solve that does not converge within ``max_iter`` iterations (a deterministic limit)
raises ``SolverFailureError``.
"""

from __future__ import annotations

from typing import Any, Literal

import casadi as ca
import numpy as np

from controllers.mpc_model import N_COMMAND, N_STATE, Model, SolverFailureError


class NlpProblem:
    """The NLP of one episode context, built once; ``solve`` returns the plan."""

    def __init__(self, model: Model, solver: Literal["fatrop", "ipopt"], max_iter: int, tolerance: float,
                 mu_init: float) -> None:
        self.model = model
        lim = model.limits
        opti = ca.Opti()
        n = model.horizon
        self.p_x0 = opti.parameter(N_STATE)
        self.p_vt = opti.parameter(3)
        xs, us, ss = [], [], []
        for k in range(n + 1):  # fatrop: x_k, then u_k, then the slack of stage k
            xs.append(opti.variable(N_STATE))
            if k < n:
                us.append(opti.variable(N_COMMAND))
                ss.append(opti.variable(1))
        cost: Any = 0  # becomes a CasADi expression with the first term
        for k in range(n):
            x, u, s = xs[k], us[k], ss[k]
            opti.subject_to(xs[k + 1] == model.next_state(x, u, self.p_vt))  # stage k's dynamics first
            if k == 0:
                opti.subject_to(x == self.p_x0)
            opti.subject_to(opti.bounded(-lim, u, lim))
            opti.subject_to(s >= 0)
            if k > 0:  # x0 is given; the soft field of view constrains the predicted states
                opti.subject_to(model.fov_constraints(x, s) <= 0)
                cost += ca.sumsqr(model.view_residuals(x))
            cost += ca.sumsqr(model.command_residuals(x, u)) + model.weights.w_slack * s
        cost += ca.sumsqr(model.view_residuals(xs[n]))
        opti.minimize(cost)
        if solver == "fatrop":
            inner = {"print_level": 0, "max_iter": max_iter, "tol": tolerance, "mu_init": mu_init}
            opti.solver("fatrop", {"structure_detection": "auto", "expand": True, "print_time": False,
                                   "debug": False, "fatrop": inner})
        else:
            opti.solver("ipopt", {"expand": True, "print_time": False},
                        {"print_level": 0, "max_iter": max_iter, "sb": "yes", "tol": tolerance,
                         "mu_init": mu_init, "warm_start_init_point": "yes"})
        x_all, u_all = ca.horzcat(*xs), ca.horzcat(*us)
        # one CasADi Function (parameters and initial guesses in, plan out): calling it skips
        # Opti's per-variable bookkeeping, which cost more than the solver's own iterations
        self._fn = opti.to_function("mpc", [self.p_x0, self.p_vt, x_all, u_all], [x_all, u_all],
                                    ["x0", "vt", "x_guess", "u_guess"], ["x", "u"])
        self._warm: tuple[np.ndarray, np.ndarray] | None = None

    def forget(self) -> None:
        """Start the next solve cold (a new episode, or a target lost)."""
        self._warm = None

    def solve(self, x0: np.ndarray, v_target: np.ndarray) -> np.ndarray:
        """(horizon, 4) commands from ``x0`` (state and previous command); raises SolverFailureError."""
        n = self.model.horizon
        if self._warm is None:
            x_guess, u_guess = np.tile(x0[:, None], (1, n + 1)), np.zeros((N_COMMAND, n))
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
        return np.clip(u_sol.T, -self.model.limits, self.model.limits)
