"""The image-based tracking loops as discrete-time python-control systems, for the PID and the EKF-IBVS.

Small-angle geometry around the set-point (target straight ahead at d*): the horizontal bearing of
the target from the camera axis is ``beta = (y_T - y_C) / d - psi`` (lateral positions, chaser
yaw), the vertical one ``(z_T - z_C) / d``. The image error the controllers see is ``-beta``
(``e_u = (u - c_x) / f_x``). The chaser's axes are the identified autopilot lags integrated to
position, sampled with a zero-order hold at the control period; the measurement reaches the
controller ``delay_steps`` periods late (0 in chasebench's env, which senses after the physics
and acts at once; 1 for a camera pipeline that delivers frame k at k+1, which is what any
``--hardware`` profile with a per-frame cost under one step gives).

The PID loop is SISO in the bearing: ``L = z^-n (C_psi P_r + C_y P_y)`` (the range in the lateral
term cancels). The EKF-IBVS loop runs through a steady-state Kalman filter of the target's relative
position and velocity (the linear EKF at the set-point), with the target velocity fed forward. Its
sensor is the bearing, which the filter turns into a position with the chaser's yaw. How it treats a
late bearing (``latency``) is the EKF's own: ``retrodiction`` (chasebench's estimator) converts it
with the yaw of the frame's time, filters at that time (position and chaser velocity both ``n``
steps old) and predicts forward with the chaser's velocities since; ``as_current`` (the estimator
before it kept a history) converts it with the current yaw and fuses it as a current measurement.
Both are built by ``control.interconnect`` from named blocks, so each signal can be probed.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Literal

import control
import numpy as np
from scipy.linalg import solve_discrete_are

from controllers.base import Limits
from controllers.ekf_ibvs import EkfIbvsConfig
from controllers.linear.autopilot import AutopilotModel
from controllers.pid import PidConfig
from controllers.typed_config import check_floats

Axis = Literal["horizontal", "vertical"]
Latency = Literal["retrodiction", "as_current"]


def discrete_pid(kp: float, ki: float, kd: float, tau: float, dt: float) -> control.TransferFunction:
    """``controllers.pid_terms.PidTerm`` without saturation: the integral includes the current
    error, the derivative is a backward difference through a first-order filter of constant tau."""
    a = dt / (tau + dt)
    z = control.tf([1, 0], [1], dt)
    return kp + ki * dt * z / (z - 1) + kd * a * (z - 1) / (dt * (z - (1 - a)))


def delay(steps: int, dt: float) -> control.TransferFunction:
    if steps < 0:
        raise ValueError(f"delay_steps={steps} is invalid: allowed >= 0")
    return control.tf([1], [1] + [0] * steps, dt)


def position_plant(model: AutopilotModel, axis: str, dt: float) -> control.StateSpace:
    """ZOH-sampled command -> (position, velocity) of one chaser axis (yaw: heading, yaw rate)."""
    lag = control.tf2ss(model.axis(axis).tf())
    n = lag.nstates
    a = np.block([[lag.A, np.zeros((n, 1))], [lag.C, np.zeros((1, 1))]])
    b = np.vstack([lag.B, lag.D])
    c = np.block([[np.zeros((1, n)), np.ones((1, 1))], [lag.C, np.zeros((1, 1))]])
    d = np.vstack([np.zeros((1, 1)), lag.D])
    return control.sample_system(control.ss(a, b, c, d), dt, method="zoh")


def kalman_gain(dt: float, accel_std: float, meas_std: float) -> np.ndarray:
    """Steady-state gain of the constant-velocity filter on (relative position, target velocity)."""
    f = np.array([[1.0, dt], [0.0, 1.0]])
    g = np.array([[dt**2 / 2], [dt]])
    h = np.array([[1.0, 0.0]])
    q = g @ g.T * accel_std**2
    p = solve_discrete_are(f.T, h.T, q, np.array([[meas_std**2]]))
    return (p @ h.T / (h @ p @ h.T + meas_std**2)).ravel()


def estimator(dt: float, gain: np.ndarray) -> control.StateSpace:
    """The filter as an LTI system: inputs (measured relative position, chaser velocity), outputs
    the posterior (relative position, target velocity). State: the prior."""
    f = np.array([[1.0, dt], [0.0, 1.0]])
    b = np.array([[-dt], [0.0]])
    k = gain.reshape(2, 1)
    ikh = np.eye(2) - k @ np.array([[1.0, 0.0]])
    return control.ss(f @ ikh, np.hstack([f @ k, b]), ikh, np.hstack([k, np.zeros((2, 1))]), dt,
                      inputs=["pm", "vc"], outputs=["phat", "vhat"], name="estimator")


def loop_margins(open_loop: control.LTI, dt: float) -> dict[str, float]:
    """Gain and phase margins from the loop's frequency response on a dense grid up to Nyquist
    (the polynomial route of ``stability_margins`` is ill-conditioned at these orders)."""
    w = np.logspace(-3, math.log10(0.999 * math.pi / dt), 4000)
    frd = control.frd(open_loop.frequency_response(w).complex.ravel(), w)
    gm, pm, _, wpc, wgc, _ = control.stability_margins(frd)
    return {"gain_margin_db": 20 * math.log10(gm) if np.isfinite(gm) and gm > 0 else math.inf,
            "phase_margin_deg": float(pm), "crossover_hz": float(wgc) / (2 * math.pi),
            "phase_crossover_hz": float(wpc) / (2 * math.pi)}


@dataclass(frozen=True)
class LoopSetup:
    distance: float = 8.0  # d*
    dt: float = 0.1
    delay_steps: int = 0
    limits: Limits = field(default_factory=Limits)

    def __post_init__(self) -> None:
        check_floats(self)


@dataclass
class TrackingLoop:
    """One controller's loop on one axis: ``closed`` maps the target's lateral (or vertical)
    position ``yt`` to the bearing error ``beta`` and the commands; ``open_loop`` is the loop gain
    broken at the sensor (``-`` the response of the sensed signal to a signal injected there)."""

    controller: str
    axis: Axis
    closed: control.InputOutputSystem
    open_loop: control.InputOutputSystem
    setup: LoopSetup

    def margins(self) -> dict[str, float]:
        poles = np.abs(control.poles(self.closed))
        # a pole on the unit circle is the EKF-IBVS's neutral mode (offset sideways, yawed to look)
        return {**loop_margins(self.open_loop, self.setup.dt), "max_pole_radius": float(poles.max()),
                "stable": bool(poles.max() < 1.0 + 1e-9)}

    def response(self, frequency_hz: np.ndarray) -> dict[str, np.ndarray]:
        """Gains from the target's velocity amplitude (m/s) to each output's amplitude at f: the
        closed loop times the sampled integrator from the target's velocity to its position."""
        w = 2 * math.pi * np.asarray(frequency_hz, dtype=float)
        dt = self.setup.dt
        resp = self.closed.frequency_response(w)
        mag = np.abs(resp.complex).reshape(len(self.closed.output_labels), -1)
        integrator = np.abs(dt / (np.exp(1j * w * dt) - 1.0))
        return {name: mag[i] * integrator for i, name in enumerate(self.closed.output_labels)}

    def predicted_peaks(self, amplitude: float, frequency_hz: float) -> dict[str, float]:
        """Peak bearing error (rad) and commands for a sine of the target's velocity."""
        return {k: float(v[0]) * amplitude for k, v in self.response(np.array([frequency_hz])).items()}


def _plants(model: AutopilotModel, axis: Axis, dt: float) -> list[control.InputOutputSystem]:
    lateral = "vy" if axis == "horizontal" else "vz"
    blocks = [control.ss(position_plant(model, lateral, dt), inputs=["v_cmd"], outputs=["yc", "vc"], name="chaser"),
              control.summing_junction(inputs=["yt", "-yc"], output="p", dt=dt, name="relative")]
    if axis == "horizontal":
        blocks.append(control.ss(position_plant(model, "yaw_rate", dt), inputs=["r_cmd"], outputs=["psi", "r"],
                                 name="yaw"))
    return blocks


def _bearing(setup: LoopSetup, axis: Axis) -> control.InputOutputSystem:
    d = setup.distance
    if axis == "horizontal":
        return control.ss([], [], [], [[1 / d, -1.0]], setup.dt, inputs=["p", "psi"], outputs=["beta"], name="camera")
    return control.ss([], [], [], [[1 / d]], setup.dt, inputs=["p"], outputs=["beta"], name="camera")


def _assemble(controller: str, axis: Axis, setup: LoopSetup, blocks: list, sensed: str,
              commands: list[str]) -> TrackingLoop:
    """Closed loop with the sensor delayed; open loop by feeding the delayed sensor from outside."""
    dt = setup.dt
    sensor = control.ss(delay(setup.delay_steps, dt), inputs=sensed, outputs=sensed + "_m", name="sensor")
    outputs = ["beta", *commands]
    closed = control.interconnect([*blocks, sensor], inplist=["yt"], outlist=outputs, outputs=outputs,
                                  name=f"{controller}_{axis}_closed", check_unused=False)
    cut = control.ss(delay(setup.delay_steps, dt), inputs="probe", outputs=sensed + "_m", name="sensor")
    through = control.interconnect([*blocks, cut], inplist=["probe"], outlist=[sensed], outputs=[sensed],
                                   name=f"{controller}_{axis}_open", check_unused=False)
    return TrackingLoop(controller, axis, closed, -through, setup)


def pid_loop(config: PidConfig, model: AutopilotModel, axis: Axis, setup: LoopSetup = LoopSetup()) -> TrackingLoop:
    dt, d, tau = setup.dt, setup.distance, config.derivative_tau
    blocks = [*_plants(model, axis, dt), _bearing(setup, axis)]
    if axis == "horizontal":
        c_psi = discrete_pid(config.k_psi, config.ki_psi, config.kd_psi, tau, dt)
        c_y = discrete_pid(config.k_y, config.ki_y, config.kd_y, tau, dt) * d  # input: e_u * d metres
        blocks += [control.ss(c_psi, inputs="beta_m", outputs="r_cmd", name="yaw_pid"),
                   control.ss(c_y, inputs="beta_m", outputs="v_cmd", name="lateral_pid")]
        commands = ["r_cmd", "v_cmd"]
    else:
        c_z = discrete_pid(config.k_z, config.ki_z, config.kd_z, tau, dt) * d
        blocks.append(control.ss(c_z, inputs="beta_m", outputs="v_cmd", name="vertical_pid"))
        commands = ["v_cmd"]
    return _assemble("pid", axis, setup, blocks, "beta", commands)


def forward_prediction(steps: int, dt: float) -> control.StateSpace:
    """The estimate at the frame's time brought to now: ``phat + n dt vhat - dt sum_{j=1..n} vc(k-j)``
    (the chaser's recorded velocities), ``vhat`` unchanged. Inputs (phat_d, vhat_d, vc)."""
    own = control.tf([0] + [-dt] * steps, [1] + [0] * steps, dt) if steps else control.tf([0], [1], dt)
    gains = control.ss([], [], [], [[1.0, steps * dt], [0.0, 1.0]], dt)
    moved = control.append(control.ss(gains), control.tf2ss(own))
    total = control.ss([], [], [], [[1.0, 0.0, 1.0], [0.0, 1.0, 0.0]], dt) * moved
    return control.ss(total, inputs=["phat_d", "vhat_d", "vc"], outputs=["phat", "vhat"], name="forward")


def ekf_loop(config: EkfIbvsConfig, model: AutopilotModel, axis: Axis, fx: float,
             setup: LoopSetup = LoopSetup(), latency: Latency = "retrodiction") -> TrackingLoop:
    """``fx`` (px): the lateral measurement noise is ``d * pixel_std / fx`` metres."""
    dt, d, ff, n = setup.dt, setup.distance, config.feedforward, setup.delay_steps
    est = config.estimator
    gain = kalman_gain(dt, est.accel_std, d * est.pixel_std / fx)
    retro = latency == "retrodiction"
    # the bearing made a position: with the yaw of the frame's time (retrodiction) or of now
    to_position = [[d, d]] if axis == "horizontal" else [[d, 0.0]]
    blocks = [*_plants(model, axis, dt), _bearing(setup, axis),
              control.ss([], [], [], to_position, dt, inputs=["beta_m", "psi_f"], outputs=["p_m"], name="to_position"),
              control.ss(delay(n if retro else 0, dt), inputs="psi", outputs="psi_f", name="frame_yaw"),
              control.ss(delay(n if retro else 0, dt), inputs="vc", outputs="vc_f", name="frame_velocity"),
              control.ss(estimator(dt, gain), inputs=["p_m", "vc_f"],
                         outputs=["phat_d", "vhat_d"] if retro else ["phat", "vhat"], name="estimator")]
    if retro:
        blocks.append(forward_prediction(n, dt))
    if axis == "horizontal":
        # vy = ff vhat + k_y (phat - psi d);  r = k_psi (phat / d - psi) + ff (vhat - vc) / d
        law = [[config.k_y, ff, -config.k_y * d, 0.0],
               [config.k_psi / d, ff / d, -config.k_psi, -ff / d]]
        blocks.append(control.ss([], [], [], law, dt, inputs=["phat", "vhat", "psi", "vc"],
                                 outputs=["v_cmd", "r_cmd"], name="ekf_law"))
        commands = ["r_cmd", "v_cmd"]
    else:
        blocks.append(control.ss([], [], [], [[config.k_z, ff]], dt, inputs=["phat", "vhat"], outputs=["v_cmd"],
                                 name="ekf_law"))
        commands = ["v_cmd"]
    return _assemble("ekf_ibvs", axis, setup, blocks, "beta", commands)


def fov_half_angles(width: int, height: int, fx: float, fy: float) -> tuple[float, float]:
    """Half field of view (rad), horizontal and vertical: the bearing at which the target leaves."""
    return math.atan(width / 2 / fx), math.atan(height / 2 / fy)
