"""The target EKF: consistency (NEES, NIS) on synthetic targets seen through the camera model,
bounded error through a dropout, outlier rejection, latency-free checks of its bookkeeping."""

import math

import numpy as np
import pytest
from scipy.stats import chi2

from perception.box import BoundingBox
from perception.camera_model import CameraIntrinsics
from perception.estimator import EstimatorConfig, TargetEstimator, camera_rotation

K = CameraIntrinsics.from_fov(400, 300, 80.0)
DT = 0.1
R_WC = camera_rotation(0.0)


def _observe(rel: np.ndarray, rng: np.random.Generator, cfg: EstimatorConfig) -> tuple[BoundingBox, float]:
    pc = R_WC.T @ rel
    u = K.fx * pc[0] / pc[2] + K.cx + rng.normal(0, cfg.pixel_std)
    v = K.fy * pc[1] / pc[2] + K.cy + rng.normal(0, cfg.pixel_std)
    d = np.linalg.norm(rel)
    rng_m = d + rng.normal(0, max(cfg.range_std_min, cfg.range_std_frac * d))
    return BoundingBox(u - 8, v - 4, u + 8, v + 4), rng_m


def _run(trajectory, runs=60, steps=120, cfg=None, seed=0):
    """Monte-Carlo NEES and NIS per step; the chaser hovers at the origin facing +x.
    ``trajectory(rng, steps)`` gives the true (positions, velocities) of one run."""
    cfg = cfg or EstimatorConfig()
    rng = np.random.default_rng(seed)
    nees = np.zeros((runs, steps))
    nis = np.full((runs, steps), np.nan)
    for r in range(runs):
        est = TargetEstimator(K, DT, cfg)
        positions, velocities = trajectory(rng, steps)
        for k in range(steps):
            box, d = _observe(positions[k], rng, cfg)
            est.step(box, d, np.zeros(3), R_WC)
            if k > 0:
                nis[r, k] = est.last_nis
            err = np.concatenate((est.position - positions[k], est.velocity - velocities[k]))
            nees[r, k] = err @ np.linalg.solve(est.covariance, err)
    return nees, nis


def _fraction_inside(avg: np.ndarray, dof: int, runs: int) -> float:
    lo, hi = chi2.ppf(0.005, dof * runs) / runs, chi2.ppf(0.995, dof * runs) / runs
    return float(np.mean((avg >= lo) & (avg <= hi)))


def test_constant_velocity_target_is_consistent():
    """The truth follows the filter's own model: constant velocity driven by white acceleration."""
    cfg = EstimatorConfig(accel_std=0.3, init_velocity_std=2.0)

    def trajectory(rng, steps):  # redrawn until the target stays in view (4-14 m, 25 deg off axis)
        while True:
            p, v = np.array([8.0, 0.0, 0.0]), rng.normal(0, 0.5, 3)
            ps, vs = [], []
            for _ in range(steps):
                ps.append(p.copy())
                vs.append(v.copy())
                a = rng.normal(0, cfg.accel_std, 3)
                p = p + v * DT + 0.5 * a * DT**2
                v = v + a * DT
            pts = np.array(ps)
            if (pts[:, 0] > 4).all() and (pts[:, 0] < 14).all() and \
                    (np.hypot(pts[:, 1], pts[:, 2]) < 0.45 * pts[:, 0]).all():
                return ps, vs

    nees, nis = _run(trajectory, cfg=cfg, steps=80)
    # the velocity starts from a broad prior (0 +- 2 m/s), so the check starts after 2 s; the
    # run-averaged NEES (6 dof) and NIS (3 dof) must sit in their 99 % chi-square bands at most steps
    # (a few excursions are chance)
    assert _fraction_inside(nees[:, 20:].mean(0), 6, nees.shape[0]) > 0.9
    assert _fraction_inside(np.nanmean(nis[:, 20:], 0), 3, nis.shape[0]) > 0.9


def test_sine_target_is_consistent_with_its_acceleration_noise():
    """A nominal sine (A = 5 m/s, f = 0.1 Hz) is not white-noise acceleration; its RMS acceleration
    (2.2 m/s^2) is under the default accel_std, so the filter must not be overconfident on it."""
    a, f = 5.0, 0.1
    w = 2 * math.pi * f

    def trajectory(rng, steps):
        phase = rng.uniform(0, 2 * math.pi)
        t = np.arange(steps) * DT
        ps = [np.array([8.0 + 0.5 * x, a / w * (math.cos(phase) - math.cos(w * x + phase)), 0.0]) for x in t]
        vs = [np.array([0.5, a * math.sin(w * x + phase), 0.0]) for x in t]
        return ps, vs

    nees, nis = _run(trajectory)
    n = nees.shape[0]
    assert nees[:, 20:].mean() < chi2.ppf(0.995, 6 * n) / n
    assert np.nanmean(nis[:, 20:]) < chi2.ppf(0.995, 3 * n) / n


def test_error_stays_bounded_through_a_20_step_dropout():
    est = TargetEstimator(K, DT)
    rng = np.random.default_rng(1)
    vel = np.array([0.5, 2.0, 0.0])
    worst = 0.0
    for k in range(80):
        pos = np.array([8.0, 0.0, 0.0]) + vel * k * DT
        box, d = _observe(pos, rng, est.config)
        est.step(None if 40 <= k < 60 else box, d, np.zeros(3), R_WC)
        if 40 <= k < 60:
            err = float(np.linalg.norm(est.position - pos))
            worst = max(worst, err)
            assert err < 3 * math.sqrt(np.trace(est.covariance[:3, :3]))  # within its own uncertainty
            assert est.ready
    assert worst < 1.0  # 2 s predicted from the learned velocity: well under the 2 m drift of no model
    assert est.stats["predict_only"] == 20


def test_outliers_are_gated_and_persistent_jumps_reinitialise():
    est = TargetEstimator(K, DT)
    rng = np.random.default_rng(2)
    for _ in range(30):
        box, d = _observe(np.array([8.0, 0.0, 0.0]), rng, est.config)
        est.step(box, d, np.zeros(3), R_WC)
    far = BoundingBox(20, 20, 36, 28)  # a false box in the corner
    est.step(far, 8.0, np.zeros(3), R_WC)
    assert est.stats["gated"] == 1
    assert np.linalg.norm(est.position - [8.0, 0.0, 0.0]) < 0.3
    for _ in range(est.config.reinit_after - 1):
        est.step(far, 8.0, np.zeros(3), R_WC)
    assert est.stats["reinits"] == 2  # the target really is there now: start again on it
    u, v = est.predicted_pixel(R_WC)
    assert (u, v) == pytest.approx(far.center, abs=1.0)


def test_chaser_motion_is_compensated():
    est = TargetEstimator(K, DT)
    rng = np.random.default_rng(3)
    chaser = np.zeros(3)
    v_c = np.array([1.0, 0.0, 0.0])
    target = np.array([8.0, 0.0, 0.0])
    for _ in range(50):
        chaser = chaser + v_c * DT
        box, d = _observe(target - chaser, rng, est.config)
        est.step(box, d, v_c, R_WC)
    assert np.linalg.norm(est.velocity) < 0.3  # the target is still; only the chaser moved
