"""Linear loop tooling against hand-derived values, the PID it models, and the simulated autopilot."""

import math

import control
import numpy as np
import pytest
from filterpy.kalman import KalmanFilter

from controllers.ekf_ibvs import EkfIbvsConfig
from controllers.linear.autopilot import AutopilotModel, response_error
from controllers.linear.design import DesignError, axis_plant, pd_for_specs
from controllers.linear.loops import (
    LoopSetup,
    discrete_pid,
    ekf_loop,
    forward_prediction,
    kalman_gain,
    loop_margins,
    pid_loop,
)
from controllers.pid import PidConfig
from controllers.pid_terms import PidTerm
from sim.step_response import step_response

DT = 0.1


def test_margins_of_a_delayed_sampled_integrator_match_the_hand_derivation():
    # L(z) = k dt / (z (z - 1)): |L| = k dt / (2 sin(theta / 2)), arg L = -90 deg - 1.5 theta, theta = w dt
    k = 2.0
    loop = control.tf([k * DT], [1, -1, 0], DT)
    m = loop_margins(loop, DT)
    theta_c = 2 * math.asin(k * DT / 2)  # |L| = 1
    assert m["crossover_hz"] == pytest.approx(theta_c / DT / (2 * math.pi), rel=1e-3)
    assert m["phase_margin_deg"] == pytest.approx(90 - 1.5 * math.degrees(theta_c), abs=0.05)
    # phase -180 at theta = pi / 3, where |L| = k dt: gain margin 1 / (k dt) = 5
    assert m["phase_crossover_hz"] == pytest.approx(math.pi / 3 / DT / (2 * math.pi), rel=1e-3)
    assert m["gain_margin_db"] == pytest.approx(20 * math.log10(1 / (k * DT)), abs=0.01)


def test_discrete_pid_is_the_pid_term_without_saturation():
    rng = np.random.default_rng(0)
    e = rng.normal(size=200)
    e[0] = 0.0  # PidTerm has no derivative on its first sample; the transfer function starts from rest
    term = PidTerm(1.3, 0.4, 0.2, limit=1e9, tau=0.2)
    ours = np.array([term.update(x, DT) for x in e])
    theirs = np.asarray(control.forced_response(discrete_pid(1.3, 0.4, 0.2, 0.2, DT), U=e).outputs)
    np.testing.assert_allclose(ours, theirs, atol=1e-9)


def test_steady_state_kalman_gain_is_where_filterpy_converges():
    sigma = 8.0 / 238.4
    kf = KalmanFilter(dim_x=2, dim_z=1)
    kf.F = np.array([[1.0, DT], [0.0, 1.0]])
    kf.H = np.array([[1.0, 0.0]])
    g = np.array([[DT**2 / 2], [DT]])
    kf.Q = g @ g.T * 2.5**2
    kf.R = np.array([[sigma**2]])
    kf.P *= 10.0
    for _ in range(500):
        kf.predict()
        kf.update(np.array([0.0]))
    np.testing.assert_allclose(kalman_gain(DT, 2.5, sigma), kf.K.ravel(), rtol=1e-6)


@pytest.mark.parametrize("axis, step, tol", [("vy", 1.0, 0.02), ("vz", -1.5, 0.02), ("yaw_rate", 0.5, 0.04)])
def test_identified_autopilot_reproduces_a_step_it_was_not_fitted_on(axis, step, tol):
    # fitted on +2 m/s and +1 rad/s steps; the fits' own RMS errors are 0.4-2.7 % of the step, so
    # 2 % (velocities) and 4 % (yaw rate, whose overshoot a second-order lag only approximates)
    model = AutopilotModel.load().axis(axis)
    rec = step_response(axis, step, seconds=3.0)
    assert response_error(model, rec.t, rec.y, step) < tol


def test_pd_from_specifications_meets_them_and_refuses_impossible_ones():
    model, pid = AutopilotModel.load(), PidConfig()
    gains = pd_for_specs(axis_plant(model, "vz", DT), 0.35, 50.0, DT, pid.derivative_tau, pid.ki_z)
    designed = pid_loop(PidConfig(k_z=gains.kp, kd_z=gains.kd), model, "vertical").margins()
    assert designed["crossover_hz"] == pytest.approx(0.35, rel=0.01)  # the grid's resolution is 0.2 %
    assert designed["phase_margin_deg"] == pytest.approx(50.0, abs=0.5)
    with pytest.raises(DesignError, match="non-negative"):
        pd_for_specs(axis_plant(model, "vz", DT), 2.0, 80.0, DT, pid.derivative_tau)
    with pytest.raises(DesignError, match="Nyquist"):
        pd_for_specs(axis_plant(model, "vz", DT), 6.0, 45.0, DT, pid.derivative_tau)


def test_a_one_step_sensor_delay_costs_phase_at_crossover():
    model = AutopilotModel.load()
    now = pid_loop(PidConfig(), model, "vertical").margins()
    late = pid_loop(PidConfig(), model, "vertical", LoopSetup(delay_steps=1)).margins()
    # same crossover; one period of delay at f_c costs 360 f_c dt degrees
    assert late["crossover_hz"] == pytest.approx(now["crossover_hz"], rel=1e-3)
    assert now["phase_margin_deg"] - late["phase_margin_deg"] == pytest.approx(360 * now["crossover_hz"] * DT,
                                                                               abs=0.3)


def test_feedforward_shrinks_the_predicted_bearing_error():
    model = AutopilotModel.load()
    pid = pid_loop(PidConfig(), model, "horizontal").predicted_peaks(5.0, 0.1)
    ekf = ekf_loop(EkfIbvsConfig(), model, "horizontal", 238.4).predicted_peaks(5.0, 0.1)
    assert ekf["beta"] < 0.5 * pid["beta"]
    # both must move the chaser with the target: the lateral command's peak is about A (5 m/s)
    assert ekf["v_cmd"] == pytest.approx(5.0, rel=0.1)


def test_forward_prediction_adds_the_targets_motion_and_removes_the_chasers():
    n = 2
    fwd = forward_prediction(n, DT)
    # a constant estimate (phat_d = 1, vhat_d = 0.5) with the chaser at 1 m/s: after n steps of history
    t = np.arange(6)
    res = control.forced_response(fwd, T=t * DT, U=np.vstack([np.ones(6), 0.5 * np.ones(6), np.ones(6)]))
    assert res.outputs[0, n:] == pytest.approx(1.0 + n * DT * 0.5 - n * DT * 1.0)
    assert res.outputs[1] == pytest.approx(0.5)


def test_a_late_bearing_fused_as_current_destabilises_the_ekf_loop_and_retrodiction_keeps_it():
    """The linear model of the estimator's latency handling: a bearing one step old, turned into a
    position with the current yaw and fused as current (the estimator before it kept a history),
    leaves the horizontal loop with about 2 deg of phase margin, the failure the simulation showed;
    fused at its frame's time and predicted forward, the loop keeps 30 deg (measured 1.9 and 30.3)."""
    model = AutopilotModel.load()
    late = LoopSetup(delay_steps=1)
    naive = ekf_loop(EkfIbvsConfig(), model, "horizontal", 238.4, late, "as_current").margins()
    retro = ekf_loop(EkfIbvsConfig(), model, "horizontal", 238.4, late, "retrodiction").margins()
    assert naive["phase_margin_deg"] < 5.0 < 25.0 < retro["phase_margin_deg"]
    now = [ekf_loop(EkfIbvsConfig(), model, "horizontal", 238.4, LoopSetup(), h).margins() for h in
           ("as_current", "retrodiction")]
    assert now[0] == pytest.approx(now[1])  # without delay the two are the same filter
