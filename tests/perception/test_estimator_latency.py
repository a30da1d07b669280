"""The target EKF under latency: a result fused at its frame's time stays consistent, age 0 is the
filter without history, and results too old or already superseded are refused and counted."""

import math
from pathlib import Path

import numpy as np
import pytest
from scipy.stats import chi2

from perception.box import BoundingBox
from perception.camera_model import CameraIntrinsics
from perception.estimator import EstimatorConfig, TargetEstimator, camera_rotation

K = CameraIntrinsics.from_fov(400, 300, 80.0)
DT = 0.1
FIXTURE = Path(__file__).parent / "data" / "estimator_zero_age.npz"


def stream(rng: np.random.Generator, steps: int, cfg: EstimatorConfig):
    """A chaser flying at 1 m/s and yawing +-0.3 rad, a target 8 m ahead at about its speed, at
    constant velocity driven by the filter's own white acceleration (redrawn until it stays 4-14 m
    ahead within 24 deg of the axis): per step the chaser's velocity, camera rotation, the true
    relative state, and the box and range seen then (None on a miss, 1 in 10)."""
    while True:
        out = _stream(rng, steps, cfg)
        rel = np.array([truth[:3] for _, _, truth, _, _ in out])
        ahead = rel[:, 0]
        if (ahead > 4).all() and (ahead < 14).all() and (np.hypot(rel[:, 1], rel[:, 2]) < 0.45 * ahead).all():
            return out


def _stream(rng: np.random.Generator, steps: int, cfg: EstimatorConfig):
    p_t, v_t = np.array([8.0, 0.0, 0.0]), np.array([1.0, 0.0, 0.0]) + rng.normal(0, 0.3, 3)
    p_c = np.zeros(3)
    out = []
    for k in range(steps):
        yaw = 0.3 * math.sin(0.5 * k * DT)
        v_c = np.array([1.0 * math.cos(yaw), 1.0 * math.sin(yaw), 0.2 * math.cos(0.3 * k * DT)])
        a = rng.normal(0, cfg.accel_std, 3)
        p_t, v_t = p_t + v_t * DT + 0.5 * a * DT**2, v_t + a * DT
        p_c = p_c + v_c * DT
        rel, r_wc = p_t - p_c, camera_rotation(yaw)
        pc = r_wc.T @ rel
        u = K.fx * pc[0] / pc[2] + K.cx + rng.normal(0, cfg.pixel_std)
        v = K.fy * pc[1] / pc[2] + K.cy + rng.normal(0, cfg.pixel_std)
        d = float(np.linalg.norm(rel))
        rng_m = d + rng.normal(0, max(cfg.range_std_min, cfg.range_std_frac * d))
        seen = rng.uniform() > 0.1
        out.append((v_c, r_wc, np.concatenate((rel, v_t)), BoundingBox(u - 8, v - 4, u + 8, v + 4) if seen else None,
                    rng_m))
    return out


def run_delayed(lag: int, latency: str = "retrodiction", runs: int = 60, steps: int = 80):
    """NEES and NIS per step when every result arrives ``lag`` steps after its frame, with its age."""
    cfg = EstimatorConfig(accel_std=0.3, init_velocity_std=2.0, latency=latency)
    rng = np.random.default_rng(11)
    nees = np.zeros((runs, steps))
    nis = np.full((runs, steps), np.nan)
    for r in range(runs):
        est = TargetEstimator(K, DT, cfg)
        data = stream(rng, steps, cfg)
        for k, (v_c, r_wc, truth, _, _) in enumerate(data):
            _, _, _, box, d = data[k - lag] if k >= lag else (None, None, None, None, None)
            before = est.stats["updates"]
            est.step(box, d, v_c, r_wc, age=lag * DT)
            if est.stats["updates"] > before:
                nis[r, k] = est.last_nis
            if est.ready:
                err = np.concatenate((est.position, est.velocity)) - truth
                nees[r, k] = err @ np.linalg.solve(est.covariance, err)
    return nees, nis


@pytest.mark.parametrize("lag", [0, 1, 2])
def test_delayed_results_fused_at_their_frames_time_are_consistent(lag):
    nees, nis = run_delayed(lag)
    n = nees.shape[0]
    # NEES (6 dof) and NIS (3 dof) averaged over the n runs and the last 5 s (after the velocity prior,
    # 0 +- 2 m/s, is learned) inside the two-sided 99 % chi-square band of a mean of n runs; the band
    # of one step's mean is wider than the time average needs, so this is the looser side (measured:
    # NEES 6.00, 5.97, 5.94 and NIS 2.95, 2.95, 2.94 for lags 0, 1, 2)
    assert chi2.ppf(0.005, 6 * n) / n < nees[:, 30:].mean() < chi2.ppf(0.995, 6 * n) / n
    assert chi2.ppf(0.005, 3 * n) / n < np.nanmean(nis[:, 30:]) < chi2.ppf(0.995, 3 * n) / n


def test_a_filter_that_fuses_late_results_as_current_is_not():
    """The check above has teeth: two steps of lag fused as if current (``latency="as_current"``, the
    filter before it kept a history) while the chaser moves and turns puts the NEES far outside its
    band (measured: 192)."""
    nees, _ = run_delayed(2, "as_current")
    assert nees[:, 30:].mean() > 3 * chi2.ppf(0.995, 6 * nees.shape[0]) / nees.shape[0]


def feed(est: TargetEstimator, data) -> np.ndarray:
    states = []
    for v_c, r_wc, _, box, d in data:
        est.step(box, d, v_c, r_wc)
        states.append(np.concatenate((est.position, est.covariance.ravel())) if est.ekf is not None
                      else np.full(42, np.nan))
    return np.array(states)


def test_zero_age_is_the_filter_without_history():
    """``estimator_zero_age.npz`` holds the estimates of the filter as it was before it kept a history
    (commit 5f52c56) on ``stream(default_rng(7), 120, EstimatorConfig())`` plus one far outlier box
    at step 60: the new filter gives the same numbers."""
    cfg = EstimatorConfig()
    data = stream(np.random.default_rng(7), 120, cfg)
    v_c, r_wc, truth, _, d = data[60]
    data[60] = (v_c, r_wc, truth, BoundingBox(10, 10, 26, 18), d)
    np.testing.assert_allclose(feed(TargetEstimator(K, DT, cfg), data), np.load(FIXTURE)["states"],
                               rtol=0, atol=1e-9)


def test_results_too_old_or_superseded_are_refused_and_counted():
    cfg = EstimatorConfig(history_steps=5)
    est = TargetEstimator(K, DT, cfg)
    data = stream(np.random.default_rng(3), 20, cfg)
    box = next(b for _, _, _, b, _ in data if b is not None)
    for k, (v_c, r_wc, _, b, d) in enumerate(data[:10]):
        est.step(b or box, d, v_c, r_wc, age=DT if k else 0.0)
    x = est.position
    v_c, r_wc, _, b, d = data[10]
    est.step(b or box, d, v_c, r_wc, age=6 * DT)  # 6 periods back: beyond the 5 kept
    assert est.stats["too_old"] == 1
    est.step(b or box, d, v_c, r_wc, age=3 * DT)  # older than the frame fused last: out of order
    est.step(b or box, d, v_c, r_wc, age=2 * DT)  # the frame fused a step ago, delivered again
    assert est.stats["stale"] == 2
    assert est.stats["updates"] + est.stats["reinits"] + est.stats["gated"] == 10
    assert np.linalg.norm(est.position - x) < 1.0  # only predicted on, three periods
