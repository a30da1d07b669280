"""PD gains from loop specifications: crossover frequency and phase margin.

For a loop ``L = C P`` with the discrete PID of ``controllers.pid_terms`` (integral gain held
fixed), the two conditions ``|L(e^{jwc dt})| = 1`` and ``arg L = -180 deg + PM`` are two real
equations, linear in ``kp`` and ``kd``: ``kp + kd D(z) = e^{j(PM - pi)} / P(z) - ki I(z)``.
"""

from __future__ import annotations

import cmath
import math
from dataclasses import dataclass

import control

from controllers.linear.autopilot import AutopilotModel
from controllers.linear.loops import delay, discrete_pid, position_plant


class DesignError(ValueError):
    """Specifications that no PD with non-negative gains can meet on this plant."""


@dataclass(frozen=True)
class PdGains:
    kp: float
    kd: float


def axis_plant(model: AutopilotModel, axis: str, dt: float, delay_steps: int = 0) -> control.TransferFunction:
    """Command -> sensed position (or heading) of one axis, sampled, with the sensor delay: the
    plant one PID term sees once the camera geometry's ``d`` has cancelled (``loops``)."""
    position = control.ss2tf(position_plant(model, axis, dt)[0, 0])
    return position * delay(delay_steps, dt)


def pd_for_specs(plant: control.TransferFunction, crossover_hz: float, phase_margin_deg: float, dt: float,
                 tau: float, ki: float = 0.0) -> PdGains:
    if not 0 < crossover_hz < 0.5 / dt:
        raise DesignError(f"crossover {crossover_hz} Hz is invalid: allowed (0, {0.5 / dt:g}) Hz (Nyquist)")
    if not 0 < phase_margin_deg < 90:
        raise DesignError(f"phase margin {phase_margin_deg} deg is invalid: allowed (0, 90) deg")
    z0 = cmath.exp(1j * 2 * math.pi * crossover_hz * dt)
    p = complex(plant(z0))
    integral = complex(discrete_pid(0.0, 1.0, 0.0, tau, dt)(z0))
    derivative = complex(discrete_pid(0.0, 0.0, 1.0, tau, dt)(z0))
    x = cmath.exp(1j * math.radians(phase_margin_deg - 180.0)) / p - ki * integral
    kd = x.imag / derivative.imag
    kp = x.real - kd * derivative.real
    if kp < 0 or kd < 0:
        raise DesignError(f"crossover {crossover_hz} Hz with {phase_margin_deg} deg of phase margin needs "
                          f"kp={kp:.3g}, kd={kd:.3g}: allowed only non-negative gains (lower the crossover "
                          f"or the margin)")
    return PdGains(kp, kd)
