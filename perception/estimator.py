"""EKF of the target's position and velocity relative to the chaser, from boxes and ranges.

State ``x = [p, v]``: the target's position relative to the chaser (m) and its velocity (m/s),
both in world-aligned axes (ENU), a constant-velocity model driven by white acceleration noise of
``accel_std``. The chaser's own motion (odometry: velocity and attitude, from the ``Measurement``)
enters the prediction as a known input: ``p' = p + dt (v - v_chaser)``.

Measurements: the box centre ``(u, v)`` in pixels through the pinhole model and the range ``d``,
measured when the scenario provides it, else from the box width and the target's known width
(``target_width * fx / w``, with a larger variance). Robustness: no update on a missed frame
(prediction only); innovations beyond the chi-square gate ``gate_probability`` are rejected as
outliers; position variance is capped at ``max_position_var`` (the estimate is then flagged
``lost`` and the next detection re-initialises the filter); ``reinit_after`` consecutive gated
detections also re-initialise it (the target really is elsewhere).

Latency (``age`` of a result, s): a box is fused at the time its frame was taken, not when it
arrives. The filter keeps the last ``history_steps`` control periods (its prior, the chaser's
velocity and camera rotation of each), goes back to the frame's period, fuses the box with that
period's camera rotation, and predicts forward again with the recorded chaser velocities
(retrodiction over a short state history). A result of age 0 takes exactly the path of a filter
without history. A result older than the history, or not newer than one already fused (the same
result delivered again while the next frame is processed, or out of order), is not fused, and
counted (``too_old``, ``stale``). ``latency = "as_current"`` is the filter as it was before the
history, fusing every result as current: an ablation, for the control analysis.

filterpy's ``ExtendedKalmanFilter`` does the algebra; this class supplies the models.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass
from typing import Literal

import numpy as np
from filterpy.kalman import ExtendedKalmanFilter
from scipy.stats import chi2

from perception.box import BoundingBox
from perception.camera_model import CameraIntrinsics
from perception.finite_floats import check_floats

_R_BODY_FROM_OPTICAL = np.array([[0.0, 0.0, 1.0], [-1.0, 0.0, 0.0], [0.0, -1.0, 0.0]])


@dataclass(frozen=True)
class EstimatorConfig:
    accel_std: float = 2.5  # m/s^2: a nominal sine's RMS acceleration is A 2 pi f / sqrt 2 = 2.2
    pixel_std: float = 1.0
    range_std_frac: float = 0.03
    range_std_min: float = 0.1
    box_range_std_frac: float = 0.12
    target_width: float = 0.57
    init_velocity_std: float = 4.0
    gate_probability: float = 0.999
    max_position_var: float = 25.0
    reinit_after: int = 3
    history_steps: int = 20  # control periods a late result may reach back (2 s at 10 Hz)
    latency: Literal["retrodiction", "as_current"] = "retrodiction"

    def __post_init__(self) -> None:
        check_floats(self)
        for name in ("accel_std", "pixel_std", "range_std_frac", "box_range_std_frac", "target_width",
                     "init_velocity_std", "max_position_var"):
            if not getattr(self, name) > 0:
                raise ValueError(f"estimator.{name}={getattr(self, name)} is invalid: allowed > 0")
        if not 0 < self.gate_probability < 1:
            raise ValueError(f"estimator.gate_probability={self.gate_probability}: allowed (0, 1)")
        if self.history_steps < 1:
            raise ValueError(f"estimator.history_steps={self.history_steps} is invalid: allowed >= 1")
        if self.latency not in ("retrodiction", "as_current"):
            raise ValueError(f"estimator.latency={self.latency!r} is invalid: allowed retrodiction, as_current")


@dataclass
class _Period:
    """One control period as the filter saw it: its prior (None before the first fix) and inputs."""

    prior: tuple[np.ndarray, np.ndarray] | None
    lost: bool
    rejected: int
    v_chaser: np.ndarray
    r_wc: np.ndarray


def camera_rotation(yaw: float, pitch: float = 0.0, roll: float = 0.0) -> np.ndarray:
    """World <- optical rotation of a forward-looking camera on a body with these ZYX angles."""
    cy, sy, cp, sp, cr, sr = math.cos(yaw), math.sin(yaw), math.cos(pitch), math.sin(pitch), math.cos(roll), \
        math.sin(roll)
    r_wb = np.array([[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                     [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                     [-sp, cp * sr, cp * cr]])
    return r_wb @ _R_BODY_FROM_OPTICAL


class TargetEstimator:
    """Feed ``step`` once per control period; read ``position``, ``velocity``, ``predicted_pixel``."""

    def __init__(self, intrinsics: CameraIntrinsics, dt: float, config: EstimatorConfig | None = None) -> None:
        self.k = intrinsics
        self.dt = dt
        self.config = c = config or EstimatorConfig()
        self._gate = float(chi2.ppf(c.gate_probability, 3))
        f = np.eye(6)
        f[:3, 3:] = dt * np.eye(3)
        q1 = np.array([[dt**4 / 4, dt**3 / 2], [dt**3 / 2, dt**2]]) * c.accel_std**2
        self._q = np.kron(q1, np.eye(3))
        self._f = f
        self._b = np.vstack((-dt * np.eye(3), np.zeros((3, 3))))
        self.reset()

    def reset(self) -> None:
        self.ekf: ExtendedKalmanFilter | None = None
        self.lost = True
        self.last_nis = math.nan
        self.rejected = 0
        self.stats = {"updates": 0, "predict_only": 0, "gated": 0, "reinits": 0, "too_old": 0, "stale": 0}
        self._periods: deque[_Period] = deque(maxlen=self.config.history_steps + 1)
        self._step = -1  # index of the current period
        self._fused = -1  # period of the newest frame fused so far

    # ------------------------------------------------------------------ models
    def _measurement(self, box: BoundingBox, range_m: float | None) -> tuple[np.ndarray, np.ndarray]:
        c = self.config
        u, v = box.center
        if range_m is not None and range_m > 0:
            d, sd = range_m, max(c.range_std_min, c.range_std_frac * range_m)
        else:
            d = c.target_width * self.k.fx / max(box.width, 1.0)
            sd = c.box_range_std_frac * d
        return np.array([u, v, d]), np.diag([c.pixel_std**2, c.pixel_std**2, sd**2])

    def _hx(self, x: np.ndarray, r_wc: np.ndarray) -> np.ndarray:
        pc = r_wc.T @ x[:3]
        z = max(pc[2], 1e-3)
        return np.array([self.k.fx * pc[0] / z + self.k.cx, self.k.fy * pc[1] / z + self.k.cy,
                         float(np.linalg.norm(x[:3]))])

    def _h_jacobian(self, x: np.ndarray, r_wc: np.ndarray) -> np.ndarray:
        pc = r_wc.T @ x[:3]
        z = max(pc[2], 1e-3)
        d_uv = np.array([[self.k.fx / z, 0.0, -self.k.fx * pc[0] / z**2],
                         [0.0, self.k.fy / z, -self.k.fy * pc[1] / z**2]]) @ r_wc.T
        h = np.zeros((3, 6))
        h[:2, :3] = d_uv
        h[2, :3] = x[:3] / max(float(np.linalg.norm(x[:3])), 1e-6)
        return h

    def _new_filter(self) -> ExtendedKalmanFilter:
        ekf = ExtendedKalmanFilter(dim_x=6, dim_z=3)
        ekf.F, ekf.Q, ekf.B = self._f, self._q, self._b
        return ekf

    def _init(self, z: np.ndarray, r: np.ndarray, r_wc: np.ndarray) -> None:
        c = self.config
        ray = r_wc @ self.k.bearing(z[0], z[1])
        ekf = self._new_filter()
        ekf.x = np.concatenate((z[2] * ray, np.zeros(3)))
        # position: range variance along the ray, pixel variance across it; velocity: a prior only
        across = (c.pixel_std / self.k.fx * z[2]) ** 2
        p_pos = across * np.eye(3) + (r[2, 2] - across) * np.outer(ray, ray)
        ekf.P = np.block([[p_pos, np.zeros((3, 3))], [np.zeros((3, 3)), c.init_velocity_std**2 * np.eye(3)]])
        self.ekf = ekf
        self.lost = False
        self.rejected = 0
        self.stats["reinits"] += 1

    # ------------------------------------------------------------------ one control period
    def step(self, box: BoundingBox | None, range_m: float | None, v_chaser_world: np.ndarray,
             r_wc: np.ndarray, age: float = 0.0) -> None:
        """Predict over dt with the chaser's velocity, then fuse this period's result if any: a box
        and range taken ``age`` seconds ago, with ``r_wc`` and the velocity those of now."""
        v_chaser_world = np.asarray(v_chaser_world, dtype=np.float64)
        self._step += 1
        if self.ekf is not None:
            self.ekf.predict(u=v_chaser_world)
            self._check_lost()
        prior = None if self.ekf is None else (self.ekf.x.copy(), self.ekf.P.copy())
        self._periods.append(_Period(prior, self.lost, self.rejected, v_chaser_world, np.asarray(r_wc)))
        if box is None:
            self.stats["predict_only"] += 1
            return
        back = round(age / self.dt) if self.config.latency == "retrodiction" else 0
        if back >= len(self._periods):
            self.stats["too_old"] += 1
            return
        if self._step - back <= self._fused:
            self.stats["stale"] += 1
            return
        self._fused = self._step - back
        if back == 0:
            self._fuse(box, range_m, r_wc)
            return
        periods = list(self._periods)[-1 - back:]
        self._restore(periods[0])
        self._fuse(box, range_m, periods[0].r_wc)
        for period in periods[1:]:  # forward again, with the chaser's recorded motion
            if self.ekf is not None:
                self.ekf.predict(u=period.v_chaser)
                self._check_lost()
            period.prior = None if self.ekf is None else (self.ekf.x.copy(), self.ekf.P.copy())
            period.lost, period.rejected = self.lost, self.rejected

    def _check_lost(self) -> None:
        assert self.ekf is not None
        if np.trace(self.ekf.P[:3, :3]) / 3 > self.config.max_position_var:
            self.lost = True

    def _restore(self, period: _Period) -> None:
        """The filter as it was after ``period``'s prediction."""
        if period.prior is None:
            self.ekf = None
        else:
            if self.ekf is None:
                self.ekf = self._new_filter()
            self.ekf.x, self.ekf.P = period.prior[0].copy(), period.prior[1].copy()
        self.lost, self.rejected = period.lost, period.rejected

    def _fuse(self, box: BoundingBox, range_m: float | None, r_wc: np.ndarray) -> None:
        """Initialise on, or gate and fuse, one result seen with camera rotation ``r_wc``."""
        z, r = self._measurement(box, range_m)
        if self.ekf is None or self.lost:
            self._init(z, r, r_wc)
            return
        h = self._h_jacobian(self.ekf.x, r_wc)
        hx = self._hx(self.ekf.x, r_wc)
        y = z - hx
        s = h @ self.ekf.P @ h.T + r
        nis = float(y @ np.linalg.solve(s, y))
        self.last_nis = nis
        if nis > self._gate:
            self.stats["gated"] += 1
            self.rejected += 1
            if self.rejected >= self.config.reinit_after:
                self._init(z, r, r_wc)
            return
        self.rejected = 0
        # linearised at the prior, so the Jacobian and prediction computed for the gate are reused
        self.ekf.update(z, lambda _x: h, lambda _x: hx, R=r)
        self.stats["updates"] += 1

    def step_from_odometry(self, box: BoundingBox | None, range_m: float | None,
                           velocity_level: tuple[float, float, float], yaw: float, pitch: float,
                           roll: float, age: float = 0.0) -> None:
        """``step`` from what a controller's measurement carries: the chaser's level-frame velocity
        and attitude (the camera on the body axis, without up-tilt), and the result's age."""
        cy, sy = math.cos(yaw), math.sin(yaw)
        vx, vy, vz = velocity_level
        v_world = np.array([cy * vx - sy * vy, sy * vx + cy * vy, vz])
        self.step(box, range_m, v_world, camera_rotation(yaw, pitch, roll), age)

    # ------------------------------------------------------------------ outputs
    @property
    def ready(self) -> bool:
        return self.ekf is not None and not self.lost

    def _filter(self) -> ExtendedKalmanFilter:
        if self.ekf is None:
            raise RuntimeError("the target estimator has no estimate before its first detection (see ready)")
        return self.ekf

    @property
    def position(self) -> np.ndarray:
        return self._filter().x[:3].copy()

    @property
    def velocity(self) -> np.ndarray:
        return self._filter().x[3:].copy()

    @property
    def covariance(self) -> np.ndarray:
        return self._filter().P.copy()

    def predicted_pixel(self, r_wc: np.ndarray) -> tuple[float, float]:
        z = self._hx(self._filter().x, r_wc)
        return float(z[0]), float(z[1])
