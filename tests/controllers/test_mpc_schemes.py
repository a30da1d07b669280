"""The MPC's real-time iteration converges to the NLP's optimum, tracks it step by step, and is
deterministic; the scheme is a config choice."""

import numpy as np
import pytest

from controllers import mpc_rti
from controllers.base import ControllerContext, Limits
from controllers.mpc import Mpc, MpcConfig
from controllers.mpc_model import Model, SolverFailureError, Weights
from controllers.mpc_nlp import NlpProblem
from controllers.mpc_rti import RtiProblem
from controllers.typed_config import ConfigError
from perception.camera_model import CameraIntrinsics

K = CameraIntrinsics.from_fov(400, 300, 80.0)
CTX = ControllerContext(0.1, K, 8.0, Limits(vx=2.0, vy=1.5, vz=1.0, yaw_rate_deg=40.0))
C = MpcConfig()
MODEL = Model.of(C.horizon, C.step, C.tau_velocity,
                 Weights(C.w_range, C.w_bearing, C.w_elevation, C.w_effort, C.w_rate, C.w_slack, C.fov_margin), CTX)
# 14 m ahead, 3 m left, 1 m up, target moving away and right; chaser at rest, heading 0.2 rad
X0 = np.array([14.0, 3.0, 1.0, 0.0, 0.0, 0.0, 0.2, 0.0, 0.0, 0.0, 0.0])
VT = np.array([1.0, -0.5, 0.2])


def nlp() -> NlpProblem:
    return NlpProblem(MODEL, "fatrop", 100, 1e-8, 1e-3)


def test_iterated_to_convergence_the_rti_reaches_the_nlp_optimum():
    """Iterated, the line-searched Gauss-Newton steps reach fatrop's optimum: the whole plan agrees
    to 1e-3 of the limits (the start is one where a full step alone would overshoot the yaw)."""
    exact = nlp().solve(X0, VT)
    rti = RtiProblem(MODEL, cold_iterations=30).solve(X0, VT)
    assert np.max(np.abs(rti - exact) / MODEL.limits) < 1e-3


def test_one_iteration_per_step_follows_the_converged_plan_in_closed_loop():
    """Flown on the model itself, one QP per step from the shifted plan lags the converged plan for
    a few steps after a cold start, then stays within 2 % of the limits of it, and ends where
    fatrop's own closed loop ends."""
    rti, exact, own = RtiProblem(MODEL, cold_iterations=3), nlp(), nlp()
    x, x_nlp = X0.copy(), X0.copy()
    gaps = []
    for _ in range(40):
        u_rti, u_nlp = rti.solve(x, VT)[0], exact.solve(x, VT)[0]
        gaps.append(float(np.max(np.abs(u_rti - u_nlp) / MODEL.limits)))
        x = np.asarray(MODEL.next_state(x, u_rti, VT)).ravel()
        x_nlp = np.asarray(MODEL.next_state(x_nlp, own.solve(x_nlp, VT)[0], VT)).ravel()
    assert max(gaps[15:]) < 0.02
    assert np.linalg.norm(x[0:3]) == pytest.approx(np.linalg.norm(x_nlp[0:3]), abs=0.05)
    assert np.linalg.norm(x[0:3]) < np.linalg.norm(X0[0:3]) - 4.0  # closing on d* = 8 m from 14.4 m


def test_plans_respect_the_limits_and_repeat_exactly():
    a, b = RtiProblem(MODEL, 3), RtiProblem(MODEL, 3)
    plans = [(a.solve(X0 * s, VT), b.solve(X0 * s, VT)) for s in (1.0, 1.5, 2.0)]
    for pa, pb in plans:
        assert np.array_equal(pa, pb)
        assert np.all(np.abs(pa) <= MODEL.limits + 1e-9)


def test_the_scheme_is_a_config_choice_and_bad_values_are_refused():
    assert isinstance(_built("rti").problem, RtiProblem)
    assert isinstance(_built("nlp").problem, NlpProblem)
    with pytest.raises(ConfigError, match="cold_iterations=0"):
        MpcConfig(cold_iterations=0)


def _built(scheme: str) -> Mpc:
    ctl = Mpc(MpcConfig(scheme=scheme))  # type: ignore[arg-type]
    ctl.reset(CTX)
    return ctl


def test_with_the_view_s_edge_crossed_the_rti_still_reaches_the_nlp_optimum():
    """A target escaping sideways at 6 m/s from 37 deg off the axis: the plan crosses the shrunk field
    of view (its slack is active, so the merit's violation term decides the line search) and the
    iterated steps still reach fatrop's optimum."""
    x0, vt = np.array([6.0, 4.5, 0.5, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]), np.array([0.0, 6.0, 0.0])
    plan = RtiProblem(MODEL, cold_iterations=30).solve(x0, vt)
    x, crossed = x0, 0.0
    for u in plan:
        x = np.asarray(MODEL.next_state(x, u, vt)).ravel()
        crossed = max(crossed, float(MODEL.view(x)[1]) ** 2 / MODEL.sin2_half_hfov)
    assert crossed > 1.1
    assert np.max(np.abs(plan - nlp().solve(x0, vt)) / MODEL.limits) < 1e-3


def test_full_steps_alone_do_not_converge_where_the_line_search_does(monkeypatch):
    """The start above, where a full Gauss-Newton step overshoots the yaw: without the line search
    thirty steps end a whole limit away from fatrop's plan."""
    monkeypatch.setattr(mpc_rti, "_STEP_FRACTIONS", (1.0,))
    plan = RtiProblem(MODEL, cold_iterations=30).solve(X0, VT)
    assert np.max(np.abs(plan - nlp().solve(X0, VT)) / MODEL.limits) > 0.5


def test_a_failed_qp_is_reported_and_the_next_solve_starts_cold(monkeypatch):
    rti = RtiProblem(MODEL, cold_iterations=3)
    rti.solve(X0, VT)
    assert rti._plan is not None
    monkeypatch.setattr(rti._qp, "stats", lambda: {"success": False, "return_status": "forced"})
    with pytest.raises(SolverFailureError, match="forced"):
        rti.solve(X0, VT)
    assert rti._plan is None  # the shifted plan is dropped
    monkeypatch.undo()
    cold = RtiProblem(MODEL, cold_iterations=3).solve(X0, VT)
    np.testing.assert_array_equal(rti.solve(X0, VT), cold)  # the same as a fresh problem's first plan
