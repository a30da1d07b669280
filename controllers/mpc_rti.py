"""The MPC's real-time iteration: one Gauss-Newton QP per control step (Diehl's RTI scheme).

The plan's commands and field-of-view slacks are the variables; the states are the model's
rollout from the measured state (single shooting, so the QP is small and dense: 5 variables and 2
constraints per stage). Each step linearises the cost's residuals and the constraints at the
previous plan shifted by one step, solves that QP once with DAQP (a dense active-set solver) and
takes the longest of four fixed fractions of its step that lowers the soft-constrained cost (the
shortest when none does: a full step can overshoot the heading). The Gauss-Newton Hessian is the
command terms' constant part, computed once, plus the view terms' ``2 J^T J``. A cold start (the
first plan, or one after a lost target) takes ``cold_iterations`` such steps from a zero plan.
Every count is fixed, so a plan never depends on the machine's speed.
"""

from __future__ import annotations

import casadi as ca
import numpy as np

from controllers.mpc_model import N_COMMAND, N_STATE, Model, SolverFailureError

_STEP_FRACTIONS = (1.0, 0.5, 0.25, 0.125)  # the line search's trials, fixed: no tolerance decides
_REGULARISATION = 1e-8  # keeps the slack's (otherwise zero) Hessian block positive definite


class RtiProblem:
    """The QP of one episode context, built once; ``solve`` returns the plan."""

    def __init__(self, model: Model, cold_iterations: int, stage_velocities: bool = False) -> None:
        """``stage_velocities``: the target's velocity is given per stage (3 x horizon, column by
        column), as a reference that knows the target's future commands predicts it; otherwise
        one velocity, held over the horizon."""
        self.model, self.cold_iterations = model, cold_iterations
        n, lim = model.horizon, model.limits
        commands, slacks = ca.SX.sym("u", N_COMMAND, n), ca.SX.sym("s", n)
        x0, v_target = ca.SX.sym("x0", N_STATE), ca.SX.sym("vt", 3, n if stage_velocities else 1)
        w = ca.vertcat(ca.vec(commands), slacks)
        params = ca.vertcat(x0, ca.vec(v_target))
        view, linear, fov = [], [], []
        x = x0
        for k in range(n):
            u = commands[:, k]
            if k > 0:  # x0 is given: its view is no decision's
                view.append(model.view_residuals(x))
                fov.append(model.fov_constraints(x, slacks[k]))
            linear.append(model.command_residuals(x, u))
            x = model.next_state(x, u, v_target[:, k] if stage_velocities else v_target)
        view.append(model.view_residuals(x))
        r_view, r_lin, h = ca.vertcat(*view), ca.vertcat(*linear), ca.vertcat(*fov)
        j_lin = ca.jacobian(r_lin, w)
        zero = ca.DM.zeros(w.numel() + params.numel())
        h_lin = ca.evalf(ca.substitute(2 * ca.mtimes(j_lin.T, j_lin), ca.vertcat(w, params), zero))
        slack_cost = ca.vertcat(ca.DM.zeros(N_COMMAND * n), model.weights.w_slack * ca.DM.ones(n))
        j_view = ca.jacobian(r_view, w)
        a = ca.densify(ca.jacobian(h, w))
        terms = ca.Function("terms", [w, params], [j_view, r_view, 2 * ca.mtimes(j_lin.T, r_lin), a, -h])
        # the QP's data as one Function: the dense J^T J runs in CasADi's matrix product, not per element
        wb, pb = ca.MX.sym("w", w.numel()), ca.MX.sym("p", params.numel())
        jv, rv, g_lin, a_mx, uba = terms(wb, pb)
        hessian = h_lin + 2 * ca.mtimes(jv.T, jv) + _REGULARISATION * ca.DM.eye(w.numel())
        gradient = g_lin + 2 * ca.mtimes(jv.T, rv) + slack_cost
        self._data = ca.Function("rti_data", [wb, pb], [hessian, gradient, a_mx, uba])
        # the soft-constrained cost with each stage's slack at least its field-of-view violation
        violation = ca.fmax(ca.vertcat(*[slacks[k] for k in range(1, n)]),
                            ca.fmax(h[0::2] + slacks[1:], h[1::2] + slacks[1:]))
        merit = ca.sumsqr(r_view) + ca.sumsqr(r_lin) + model.weights.w_slack * (slacks[0] + ca.sum1(violation))
        merit_of = ca.Function("rti_merit", [w, params], [merit]).map(len(_STEP_FRACTIONS) + 1)
        step = ca.MX.sym("step", w.numel())
        lbw = np.concatenate((np.tile(-lim, n), np.zeros(n)))
        ubw = np.concatenate((np.tile(lim, n), np.full(n, np.inf)))
        points = ca.horzcat(*[ca.fmin(ca.fmax(wb + f * step, lbw), ubw) for f in (0.0, *_STEP_FRACTIONS)])
        # the merit at the plan and at each trial point of the line search, in one call
        self._merits = ca.Function("rti_merits", [wb, step, pb], [merit_of(points, ca.repmat(pb, 1, points.shape[1]))])
        self._lbw, self._ubw = lbw, ubw
        self._qp = ca.conic("rti_qp", "daqp", {"h": ca.Sparsity.dense(w.numel(), w.numel()),
                                                "a": ca.Sparsity.dense(*a.shape)}, {"error_on_fail": False})
        self._plan: np.ndarray | None = None

    def forget(self) -> None:
        """Start the next solve cold (a new episode, or a target lost)."""
        self._plan = None

    def _iterate(self, w: np.ndarray, params: np.ndarray) -> np.ndarray:
        hessian, gradient, a, uba = self._data(w, params)
        sol = self._qp(h=hessian, g=gradient, a=a, lba=-np.inf, uba=uba, lbx=self._lbw - w, ubx=self._ubw - w)
        stats = self._qp.stats()
        if not stats.get("success", False):
            raise SolverFailureError(str(stats.get("return_status", "the QP failed")))
        step = np.asarray(sol["x"]).ravel()
        if not np.all(np.isfinite(step)):
            raise SolverFailureError("the QP's step is not finite")
        merits = np.asarray(self._merits(w, step, params)).ravel()
        lower = np.flatnonzero(merits[1:] < merits[0])
        fraction = _STEP_FRACTIONS[lower[0] if lower.size else -1]  # the first that lowers it, else the shortest
        return np.clip(w + fraction * step, self._lbw, self._ubw)

    def solve(self, x0: np.ndarray, v_target: np.ndarray) -> np.ndarray:
        """(horizon, 4) commands from ``x0`` (state and previous command) and the target's velocity
        (3, or 3 x horizon with ``stage_velocities``); raises SolverFailureError."""
        n = self.model.horizon
        params = np.concatenate((x0, np.asarray(v_target).ravel(order="F")))
        if self._plan is None:
            w, iterations = np.zeros(n * (N_COMMAND + 1)), self.cold_iterations
        else:  # the previous plan, shifted by one step
            w, iterations = self._plan, 1
        try:
            for _ in range(iterations):
                w = self._iterate(w, params)
        except SolverFailureError:
            self._plan = None
            raise
        commands, slacks = w[: N_COMMAND * n].reshape(n, N_COMMAND), w[N_COMMAND * n:]
        self._plan = np.concatenate((commands[1:].ravel(), commands[-1], slacks[1:], slacks[-1:]))
        return commands.copy()
